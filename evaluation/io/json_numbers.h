#pragma once
// Whole numbers read back from the JSON files the bench writes and a user may edit or damage
// (sweep and tune plans, point records, sensor-replay manifests, metrics.json). nlohmann's
// get<int>() casts a floating value to the integer type, which is undefined beyond that type's
// range (fuzz_sweep_plan found `"pgt_sweep_plan": 1.9e37`), and wraps an integer that does not
// fit. These take only integer values within the type's range.
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace pgt::eval {

// j as Int when it is a JSON integer within Int's range, else nullopt (a float, a string, null,
// an object, or a whole number out of range).
template <typename Int, typename Json>
std::optional<Int> whole_number(const Json& j) {
  static_assert(std::numeric_limits<Int>::is_integer, "whole_number reads integer types");
  constexpr auto max = static_cast<std::uint64_t>(std::numeric_limits<Int>::max());
  if (j.is_number_unsigned()) {
    const std::uint64_t v = j.template get<std::uint64_t>();
    if (v > max) return std::nullopt;
    return static_cast<Int>(v);
  }
  if (j.is_number_integer()) {
    const std::int64_t v = j.template get<std::int64_t>();
    if (v < 0) {
      if constexpr (!std::numeric_limits<Int>::is_signed) return std::nullopt;
      else if (v < static_cast<std::int64_t>(std::numeric_limits<Int>::min())) return std::nullopt;
    } else if (static_cast<std::uint64_t>(v) > max) {
      return std::nullopt;
    }
    return static_cast<Int>(v);
  }
  return std::nullopt;
}

// The same, or std::out_of_range "WHAT: expected a whole number from MIN to MAX".
template <typename Int, typename Json>
Int require_whole_number(const Json& j, const std::string& what) {
  if (const auto v = whole_number<Int>(j)) return *v;
  throw std::out_of_range(what + ": expected a whole number from " + std::to_string(std::numeric_limits<Int>::min()) +
                           " to " + std::to_string(std::numeric_limits<Int>::max()));
}

}  // namespace pgt::eval
