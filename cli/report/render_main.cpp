// envmap-conform-report: renders a results.json as report.html, with charts (PLplot) and heat
// maps (OpenImageIO). A program of its own, so that the command line, which runs it when a
// report is due, does not load those libraries' dependencies at every start.
#include <cstdio>
#include <cstring>
#include <exception>

#include "html.hpp"
#include "results.hpp"

int main(int argc, char** argv) {
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf(
        "usage: envmap-conform-report RESULTS.json OUT_DIR\n"
        "Renders RESULTS.json as OUT_DIR/report.html, with charts/*.svg, heat/*.png and\n"
        "cases/*.txt beside it. Exit status: 0 written, 1 failed, 2 bad usage.\n");
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: envmap-conform-report RESULTS.json OUT_DIR\n");
    return 2;
  }
  try {
    envmap::report::writeReport(argv[2], envmap::report::readResults(argv[1]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "envmap-conform-report: %s\n", e.what());
    return 1;
  }
  return 0;
}
