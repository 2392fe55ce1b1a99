// One driver per name for the whole test process, started on first use and released when the
// tests end: before static destruction, because Mesa tears its threads down in its own atexit
// handlers, and a context destroyed after them crashes.
#pragma once

#include <map>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "envmap/driver.hpp"

namespace envmap {

// ctest's names show a probe setup and a stage by name, not as bytes.
inline void PrintTo(const ProbeSetup& s, std::ostream* os) {
  *os << probeName(s.kind) << "/" << methodName(s.method) << "/" << s.faceSize << "/"
      << formatName(s.format) << (s.seamless ? "" : "/non-seamless");
}
inline void PrintTo(Stage s, std::ostream* os) {
  *os << stageName(s);
}

}  // namespace envmap

namespace envmap::test {

class SharedDrivers : public testing::Environment {
 public:
  // The driver, or null with `reason` set.
  static Driver* get(const std::string& name, std::string& reason) {
    auto it = started().find(name);
    if (it == started().end()) it = started().emplace(name, createDriver(name)).first;
    reason = it->second.reason;
    return it->second.driver.get();
  }
  void TearDown() override { started().clear(); }

 private:
  static std::map<std::string, DriverStart>& started() {
    static std::map<std::string, DriverStart> drivers;
    return drivers;
  }
};

// Registered once per test executable (inline: one instance across its files).
inline const testing::Environment* const kSharedDrivers =
    testing::AddGlobalTestEnvironment(new SharedDrivers);

}  // namespace envmap::test
