// The seed's table of light speeds, as refraction presets. The seed gives c_medium / c_vacuum
// ("Air: 99.97%, Glass: 52.2% to 59%, Water: 75.19%, Sapphire: 56.50%, Diamond: 41.33%"), so a
// medium's index of refraction is n = 1 / ratio, and GLSL's refract() takes
// eta = n_from / n_to for light passing from one medium into the other.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace envmap {

struct Material {
  std::string_view name;
  double speedRatio;  // c_medium / c_vacuum, from the seed
  double ior() const { return 1.0 / speedRatio; }
};

// vacuum (the table's reference, ratio 1), air, glass-low (52.2%, the densest glass of the
// seed's range), glass-high (59%), water, sapphire, diamond.
std::span<const Material> materials();
std::optional<Material> materialByName(std::string_view name);

// eta = n_from / n_to: the ratio refract() takes for light going from `from` into `to`.
inline double eta(const Material& from, const Material& to) {
  return from.ior() / to.ior();
}

}  // namespace envmap
