// Checks shared by the commands' options (CLI11 validators: they see the text as typed).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "envmap/driver.hpp"
#include "envmap/picture_layout.hpp"

namespace envmap::cli {

// --driver: a backend (gl-osmesa, vulkan) or a full name (vulkan/swiftshader).
inline CLI::Validator driverNameCheck() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        if (knownDriverName(name)) return "";
        return fmt::format("unknown driver '{}' (known: {}, or vulkan/<device>)",
                           name.substr(0, 40), fmt::join(driverNames(), ", "));
      },
      "DRIVER");
}

// --driver's help: every backend, and how a device is named.
inline std::string driverHelp(const std::string& what) {
  return fmt::format(
      "{}: {}, each alone or as <backend>/<device> (vulkan/lavapipe, vulkan/swiftshader, "
      "gl-egl/llvmpipe); zink is gl-egl under MESA_LOADER_DRIVER_OVERRIDE=zink",
      what, fmt::join(driverNames(), ", "));
}

// A whole number written in decimal digits, in [lo, hi]: no sign, no exponent, no fraction,
// nothing after it, so "-1", "1e3" and "64x" are refused rather than read as something else.
inline CLI::Validator wholeIn(uint64_t lo, uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return fmt::format("'{}' is not a whole number (decimal digits only)",
                             text.substr(0, 40));
        errno = 0;
        const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
        if (text.size() > 20 || errno == ERANGE || v < lo || v > hi)
          return fmt::format("{} is not in {}..{}", text.substr(0, 40), lo, hi);
        return "";
      },
      fmt::format("INT in [{} - {}]", lo, hi));
}

// A finite decimal number in [lo, hi] and nothing after it: "nan", "inf", "1x" and "" are
// refused (NaN compares false with every bound, so a plain range check lets it through).
inline CLI::Validator numberIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) ||
            text.find_first_not_of("0123456789.+-eE") != std::string::npos)
          return fmt::format("'{}' is not a finite decimal number", text.substr(0, 40));
        if (v < lo || v > hi) return fmt::format("{} is not in {}..{}", text.substr(0, 40), lo, hi);
        return "";
      },
      fmt::format("NUMBER in [{} - {}]", lo, hi));
}

// An option whose value names a file or folder: given empty, it names nothing (CLI11 would
// take '' as "not given", and the command would silently write nothing).
inline CLI::Validator nonEmptyPath(const char* what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        return text.empty() ? fmt::format("an empty path is not a {}", what) : "";
      },
      "PATH");
}

// A map file's layout (picture_layout.hpp).
inline std::string layoutNames() {
  std::string names;
  for (int l = 0; l < kPictureLayoutCount; ++l)
    names += fmt::format("{}{}", l ? ", " : "", layoutName(PictureLayout(l)));
  return names;
}
inline CLI::Validator layoutCheck() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        if (layoutFromName(name)) return "";
        return fmt::format("unknown layout '{}' (known: {})", name.substr(0, 40), layoutNames());
      },
      "LAYOUT");
}

// A user's map for the scene: `name` FILE and `name`-layout L (scene --map, run --scene-map).
inline void addMapOptions(CLI::App* sub, const std::string& name, std::string& file,
                          std::string& layout) {
  sub->add_option(name, file,
                  "a map file (EXR, HDR, PNG, JPEG; a faces pattern with {face}): the scene is "
                  "also drawn with its colours and judged by the colour error a viewer sees")
      ->check(nonEmptyPath("file"));
  sub->add_option(name + "-layout", layout,
                  "its layout: " + layoutNames() + " (default: the file's)")
      ->check(layoutCheck());
}

}  // namespace envmap::cli
