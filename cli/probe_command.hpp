// `envmap-conform probe`: ask a driver what it returns for given inputs.
#pragma once

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "envmap/driver.hpp"

namespace envmap::cli {

// Exit status when the driver or the probe is not supported here (bad usage is 2).
constexpr int kNotSupported = 3;

struct NotSupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --driver's check: a backend (gl-osmesa, vulkan) or a full name (vulkan/swiftshader).
inline CLI::Validator driverNameCheck() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        if (knownDriverName(name)) return "";
        return fmt::format("unknown driver '{}' (known: {}, or vulkan/<device>)", name,
                           fmt::join(driverNames(), ", "));
      },
      "DRIVER");
}

void addProbeCommand(CLI::App& app);

}  // namespace envmap::cli
