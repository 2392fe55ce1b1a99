// The CSV that `probe` prints and `judge` reads, in a library of its own so that the fuzz
// targets (suites/fuzz/) test the same reader.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "envmap/probe.hpp"

namespace envmap::cli {

// The input columns, then what came back (the vector rx,ry,rz or tx,ty,tz; the texel face,i,j,
// "none,," for a value the cube map does not hold; LINEAR's blend r,g,b,a). A cube map array's
// lookup, linear and gather take the layer coordinate after x,y,z (`layer`), and its lookup
// comes back raw, its alpha naming the layer (cubeArrayTexels).
// The numbers of one input line: inputColumns(kind), and the layer coordinate of an array.
int textColumns(const ProbeSetup& setup);
// One sample's inputs in the probe's layout (probe.hpp) from its textColumns() numbers.
void appendInputs(const ProbeSetup& setup, const float* values, std::vector<glm::vec4>& in);
// Whether the probe's readback is written raw (r,g,b,a: a filter's blend, an array's texel, a
// compressed cube's decoded texel), not as a texel.
bool rawReadback(const ProbeSetup& setup);
// The header line, without its newline.
std::string probeCsvHeader(const ProbeSetup& setup);

// The rows of a probe CSV as the probe's inputs and the readback they stand for.
struct Readbacks {
  std::vector<glm::vec4> in, out;
  std::vector<int> lines;  // each sample's line in the file
};

// The rows of `text` (named `source` in errors), after its header line; a malformed row throws
// InputError "SOURCE:LINE: ...". `size` is the cube face size of the lookups.
Readbacks readReadbacks(std::istream& text, const std::string& source, const ProbeSetup& setup,
                        int size);

// A CSV field as RFC 4180 writes it: quoted, inner quotes doubled, where it holds a comma, a
// quote or a line break (the detail column's vectors hold commas).
std::string csvField(const std::string& text);

}  // namespace envmap::cli
