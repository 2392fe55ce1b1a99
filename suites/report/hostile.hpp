// What the hostile-input tests share (hostile_input_test.cpp, hostile_files_test.cpp): one
// scratch folder for the process (with an empty goldens/ and a plain file named "file"), a
// small real run's and scene study's results made once for all test processes (the seeds), and
// those results altered and written.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace envmap::test {

const std::filesystem::path& dir();
// The seeds' folder ($ENVMAP_HOSTILE_SEEDS or dir()); makeSeeds fills one (HostileSeeds does).
std::filesystem::path seedsDir();
void makeSeeds(const std::filesystem::path& under);
const nlohmann::json& results();   // the small run's results.json
std::filesystem::path sceneRun();  // the small scene study's folder
// `change` applied to r, written as <name>.json in dir(); its path.
std::string writeJson(const std::string& name, nlohmann::json r,
                      const std::function<void(nlohmann::json&)>& change);
std::string writeResults(const std::string& name,
                         const std::function<void(nlohmann::json&)>& change);
std::string writeSceneResults(const std::string& name,
                              const std::function<void(nlohmann::json&)>& change);
// compare against gl-osmesa's golden, altered by `change`, written as <name>.json.
std::string compareWithAltered(const std::string& name,
                               const std::function<void(nlohmann::json&)>& change);
std::string quoted(const std::filesystem::path& p);  // in single quotes, for a shell line

}  // namespace envmap::test
