// Enum values named by a table in enum order: the look-up every such table shares.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace envmap {

template <typename E, size_t N>
std::optional<E> fromName(const std::array<std::string_view, N>& names, std::string_view name) {
  for (size_t k = 0; k < N; ++k)
    if (names[k] == name) return E(k);
  return std::nullopt;
}

}  // namespace envmap
