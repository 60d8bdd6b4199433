#pragma once
// Enum values and their names in one table per enum, read both ways: the
// names of files, flags and logs, and the value a user's text names.
//
//   constexpr EnumNames<Interpolation, 2> kInterpolationNames = {{
//       {Interpolation::kBilinear, "bilinear"}, {Interpolation::kNearest, "nearest"}}};
//   name_of(kInterpolationNames, Interpolation::kNearest)             -> "nearest"
//   value_of(kInterpolationNames, "cubic", "interpolation")           -> InputError:
//       "interpolation: expected bilinear or nearest, got 'cubic'"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "projection/core/error.h"

namespace dome {

template <class E, size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

template <class E, size_t N>
const char* name_of(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "?";
}

template <class E, size_t N>
std::optional<E> find_value(const EnumNames<E, N>& names, std::string_view name) {
  for (const auto& [v, n] : names) {
    if (name == n) return v;
  }
  return std::nullopt;
}

// "a, b or c": the names, for messages.
template <class E, size_t N>
std::string names_list(const EnumNames<E, N>& names) {
  std::string s;
  for (size_t i = 0; i < N; ++i)
    s += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].second);
  return s;
}

// The value named `name`; InputError("", 0, field, "expected a, b or c, got 'x'") otherwise.
template <class E, size_t N>
E value_of(const EnumNames<E, N>& names, const std::string& name, const std::string& field) {
  if (const auto v = find_value(names, name)) return *v;
  throw InputError("", 0, field, "expected " + names_list(names) + ", got '" + name + "'");
}

}  // namespace dome
