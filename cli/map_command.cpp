#include "map_command.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "exits.hpp"
#include "map_reader.hpp"

namespace envmap::cli {

void addMapCommand(CLI::App& app) {
  CLI::App* map = app.add_subcommand(
      "map",
      "environment-map files: write the orientation map in a layout (make), check one "
      "read back (check); --help for each");
  map->prefix_command();
  map->set_help_flag();  // envmap-conform-maps answers --help
  map->callback([map] {
    const std::string program = mapsProgram().string();
    std::vector<std::string> args = map->remaining();
    std::vector<char*> argv = {const_cast<char*>(program.c_str())};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(nullptr);
    execv(program.c_str(), argv.data());
    throw NotSupported(fmt::format("map: cannot run {} ({})", program, std::strerror(errno)));
  });
}

}  // namespace envmap::cli
