// `envmap-conform probe`: ask a driver what it returns for given inputs.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "envmap/probe.hpp"

namespace envmap::cli {

// Exit status when the driver or the probe is not supported here (bad usage is 2).
constexpr int kNotSupported = 3;

struct NotSupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The CSV `probe` prints and `judge` reads: the input columns, then what came back (the
// vector rx,ry,rz or tx,ty,tz; the texel face,i,j, "none,," for a value the cube map does not
// hold; LINEAR's blend r,g,b,a). The header line, without its newline:
std::string probeCsvHeader(ProbeKind kind);

void addProbeCommand(CLI::App& app);

}  // namespace envmap::cli
