#include "envmap/materials.hpp"

#include <array>

namespace envmap {

namespace {
constexpr std::array<Material, 7> kMaterials = {{
    {"vacuum", 1.0},
    {"air", 0.9997},
    {"glass-low", 0.522},
    {"glass-high", 0.59},
    {"water", 0.7519},
    {"sapphire", 0.5650},
    {"diamond", 0.4133},
}};
}  // namespace

std::span<const Material> materials() {
  return kMaterials;
}

std::optional<Material> materialByName(std::string_view name) {
  for (const Material& m : kMaterials)
    if (m.name == name) return m;
  return std::nullopt;
}

}  // namespace envmap
