#include "exits.hpp"

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace envmap::cli {

int runMain(CLI::App& app, int argc, char** argv, const std::string& prog,
            const std::vector<std::string>& commands, const MoreExits& more) {
  const std::string first = argc > 1 ? argv[1] : "";
  if (argc == 1 ||
      (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end())) {
    fmt::print(stderr, "envmap-conform: error: {}; the {}commands: {} (--help for each)\n",
               argc == 1 ? std::string("a command is required")
                         : fmt::format("'{}' is not a {}command", first.substr(0, 40), prog),
               prog, fmt::join(commands, ", "));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 2;
  } catch (const RunFailed& e) {
    return e.status;
  } catch (const NotSupported& e) {
    fmt::print(stderr, "envmap-conform: not supported: {}\n", e.what());
    return kNotSupported;
  } catch (const RecordRefused& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    if (more)
      if (const std::optional<int> status = more(e)) return *status;
    // Never an abort: a one-line error.
    fmt::print(stderr, "envmap-conform: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace envmap::cli
