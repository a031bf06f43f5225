#pragma once
// params/: declared parameters, the one mechanism every stage's settings go through.
// It holds the declaration of one key (Parameter: dotted key, type, range, unit, one line of doc,
// and how to read and write its field), the table of one configuration struct (ParameterTable),
// the one text-to-value parser, and the registry from a key's prefix to its table (registry.h).
// It may use the C++ standard library alone: nothing of the project, so that every room (the
// tracker's stages, the evaluation) can declare its keys here, and none depends on another for it.
//
// Each configuration field is declared once: its member, with the default as its initializer, in
// the config's header, and its row (key, range, unit, doc) in the config's table; the table reads
// the default from a default-constructed struct, so no row repeats a default. Parsing from text,
// range checks, listing of current values and the `pgt params` text all come from that row.
//
// Cross-field rules (min < max pairs, multiples, odd sizes) stay in each config's validate(),
// which returns the same ParameterError (parameter_error.h: the one shape of a check).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "params/parameter_error.h"

namespace pgt::params {

// ---- Text to value ---------------------------------------------------------------------------
// Integers: decimal digits with a '-' for signed types only; the type's range is checked (a
// negative value for an unsigned field is an error, never a wrap-around). Reals: decimal or
// exponent notation, finite. Booleans: true/false, 1/0, yes/no, on/off. No spaces, no '+'.
// On failure the result is empty and `why` says what was expected.

template <class T>
std::optional<T> parse_value(std::string_view text, std::string& why) {
  const char* const begin = text.data();
  const char* const end = text.data() + text.size();
  const std::string quoted = "'" + std::string(text) + "'";
  if constexpr (std::is_same_v<T, bool>) {
    if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
    if (text == "false" || text == "0" || text == "no" || text == "off") return false;
    why = "expected true or false (or 1/0, yes/no, on/off), got " + quoted;
    return std::nullopt;
  } else if constexpr (std::is_integral_v<T>) {
    constexpr int bits = std::numeric_limits<T>::digits + (std::is_signed_v<T> ? 1 : 0);
    const std::string kind = std::string(std::is_signed_v<T> ? "" : "unsigned ") + std::to_string(bits) + "-bit integer";
    if (std::is_unsigned_v<T> && !text.empty() && text.front() == '-') {
      why = "must not be negative (an " + kind + "), got " + quoted;
      return std::nullopt;
    }
    T value{};
    const auto [stop, ec] = std::from_chars(begin, end, value);
    if (ec == std::errc::result_out_of_range && stop == end) {
      why = quoted + (std::is_signed_v<T> ? " does not fit a " : " does not fit an ") + kind;
      return std::nullopt;
    }
    if (text.empty() || ec != std::errc() || stop != end) {
      why = "expected an integer, got " + quoted;
      return std::nullopt;
    }
    return value;
  } else {
    static_assert(std::is_floating_point_v<T>, "parse_value: bool, integer or floating-point types");
    T value{};
    const auto [stop, ec] = std::from_chars(begin, end, value);
    if (text.empty() || (ec != std::errc() && ec != std::errc::result_out_of_range) || stop != end) {
      why = "expected a number, got " + quoted;
      return std::nullopt;
    }
    if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
      why = "expected a finite number, got " + quoted;
      return std::nullopt;
    }
    return value;
  }
}

// Value to text: the shortest text that parses back to the same value.
template <class T>
std::string format_value(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    char buffer[64];
    const auto [stop, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    return ec == std::errc() ? std::string(buffer, stop) : std::string("?");
  } else {
    return std::string(value);
  }
}

// ---- Ranges ----------------------------------------------------------------------------------
// Written as intervals: "[1, 65535]", "(0, 10]", "[0, inf)", "(-inf, inf)"; the text is what
// `pgt params` shows, the bounds are what set() and check() enforce.
struct Range {
  std::string text;
  long double lo = -std::numeric_limits<long double>::infinity();
  long double hi = std::numeric_limits<long double>::infinity();
  bool lo_open = true, hi_open = true;

  // Throws std::logic_error on an interval written otherwise (a declaration's mistake).
  explicit Range(std::string interval);
  bool contains(long double v) const;
  // "must be > 0", "must be <= 10", "must be in [0, 0.5)".
  std::string rule() const;
};

// ---- One declared parameter ------------------------------------------------------------------

template <class Config>
struct Parameter {
  std::string key;    // full dotted key, e.g. "tracker.grid.rows"
  std::string type;   // int, uint64, real, bool, choice, text
  std::string range;  // "[1, 65535]", "seed|journal", or "" where any value of the type goes
  std::string unit;   // "m", "m/s", "px", "cells", "-" for none
  std::string doc;    // one line
  // Parses text into the field, range included: nullopt, or why not (the field is left alone then).
  std::function<std::optional<std::string>(Config&, std::string_view)> set;
  std::function<std::string(const Config&)> get;
  // The field's current value against the range: nullopt, or why not (configs built in code).
  std::function<std::optional<std::string>(const Config&)> check;
};

// What `pgt params` shows of one key.
struct ParameterInfo {
  std::string key, type, default_value, range, unit, doc;
};

namespace detail {

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "uint" + std::to_string(std::numeric_limits<T>::digits);
  else if constexpr (std::is_integral_v<T>) return "int";
  else return "real";
}

// A field reached through one or two member pointers (config.grid.rows).
template <class Config, class T>
struct Member {
  std::function<T&(Config&)> ref;
  std::function<const T&(const Config&)> cref;
};

template <class Config, class T>
Member<Config, T> member(T Config::*m) {
  return {[m](Config& c) -> T& { return c.*m; }, [m](const Config& c) -> const T& { return c.*m; }};
}
template <class Config, class Inner, class T>
Member<Config, T> member(Inner Config::*outer, T Inner::*inner) {
  return {[outer, inner](Config& c) -> T& { return (c.*outer).*inner; },
          [outer, inner](const Config& c) -> const T& { return (c.*outer).*inner; }};
}

template <class T>
std::optional<std::string> in_range(const Range& range, const T& value) {
  if (range.contains(static_cast<long double>(value))) return std::nullopt;
  return range.rule() + ", got " + format_value(value);
}

template <class Config, class T>
Parameter<Config> number(std::string key, Member<Config, T> field, std::string range_text, std::string unit, std::string doc) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "number(): an integer or real field");
  const Range range(range_text);
  Parameter<Config> p{std::move(key), type_name<T>(), range.text, std::move(unit), std::move(doc), {}, {}, {}};
  p.set = [field, range](Config& c, std::string_view text) -> std::optional<std::string> {
    std::string why;
    const std::optional<T> value = parse_value<T>(text, why);
    if (!value) return why;
    if (auto bad = in_range(range, *value)) return bad;
    field.ref(c) = *value;
    return std::nullopt;
  };
  p.get = [field](const Config& c) { return format_value(field.cref(c)); };
  p.check = [field, range](const Config& c) { return in_range(range, field.cref(c)); };
  return p;
}

}  // namespace detail

// ---- Declarations ----------------------------------------------------------------------------

// An integer or real field with its range: number("tracker.particles_per_cell",
// &TrackerConfig::particles_per_cell, "[1, 65535]", "particles", "N_C, eq. 1 and 12").
template <class Config, class T>
Parameter<Config> number(std::string key, T Config::*m, std::string range, std::string unit, std::string doc) {
  return detail::number(std::move(key), detail::member(m), std::move(range), std::move(unit), std::move(doc));
}
// The same for a field of a nested struct (config.grid.rows).
template <class Config, class Inner, class T>
Parameter<Config> number(std::string key, Inner Config::*outer, T Inner::*inner, std::string range, std::string unit,
                         std::string doc) {
  return detail::number(std::move(key), detail::member(outer, inner), std::move(range), std::move(unit), std::move(doc));
}

// An integer or real field without range (any value of its type, finite for reals).
template <class Config, class T>
Parameter<Config> number(std::string key, T Config::*m, std::string unit, std::string doc) {
  const bool integral = std::is_integral_v<T>;
  return number(std::move(key), m, integral ? "[-inf, inf]" : "(-inf, inf)", std::move(unit), std::move(doc));
}

template <class Config>
Parameter<Config> flag(std::string key, bool Config::*m, std::string doc) {
  Parameter<Config> p{std::move(key), "bool", "true|false", "-", std::move(doc), {}, {}, {}};
  p.set = [m](Config& c, std::string_view text) -> std::optional<std::string> {
    std::string why;
    const auto value = parse_value<bool>(text, why);
    if (!value) return why;
    c.*m = *value;
    return std::nullopt;
  };
  p.get = [m](const Config& c) { return format_value(c.*m); };
  p.check = [](const Config&) { return std::optional<std::string>(); };
  return p;
}

// An optional real: "auto" (its default) leaves it unset.
template <class Config, class T>
Parameter<Config> optional_number(std::string key, std::optional<T> Config::*m, std::string range_text, std::string unit,
                                  std::string doc) {
  const Range range(range_text);
  Parameter<Config> p{std::move(key), detail::type_name<T>() + " or auto", range.text, std::move(unit), std::move(doc),
                      {}, {}, {}};
  p.set = [m, range](Config& c, std::string_view text) -> std::optional<std::string> {
    if (text == "auto") {
      (c.*m).reset();
      return std::nullopt;
    }
    std::string why;
    const std::optional<T> value = parse_value<T>(text, why);
    if (!value) return why + " or auto";
    if (auto bad = detail::in_range(range, *value)) return bad;
    c.*m = *value;
    return std::nullopt;
  };
  p.get = [m](const Config& c) { return (c.*m) ? format_value(*(c.*m)) : std::string("auto"); };
  p.check = [m, range](const Config& c) -> std::optional<std::string> {
    return (c.*m) ? detail::in_range(range, *(c.*m)) : std::nullopt;
  };
  return p;
}

// One of named values (an enum, or a string with a fixed set of values).
template <class Config, class T>
Parameter<Config> choice(std::string key, T Config::*m, std::vector<std::pair<std::string, T>> names, std::string doc) {
  std::string range, expected;
  for (std::size_t i = 0; i < names.size(); ++i) {
    range += (i ? "|" : "") + names[i].first;
    expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].first;
  }
  Parameter<Config> p{std::move(key), "choice", range, "-", std::move(doc), {}, {}, {}};
  p.set = [m, names, expected](Config& c, std::string_view text) -> std::optional<std::string> {
    for (const auto& [name, value] : names) {
      if (name != text) continue;
      c.*m = value;
      return std::nullopt;
    }
    return "expected " + expected + ", got '" + std::string(text) + "'";
  };
  p.get = [m, names](const Config& c) {
    for (const auto& [name, value] : names)
      if (c.*m == value) return name;
    return std::string("?");
  };
  p.check = [m, names, range](const Config& c) -> std::optional<std::string> {
    for (const auto& named : names)
      if (c.*m == named.second) return std::nullopt;
    return "must be one of " + range;
  };
  return p;
}

// Free text, or anything a declaration needs its own code for (a file to resolve, a preset).
template <class Config>
Parameter<Config> custom(std::string key, std::string type, std::string range, std::string unit, std::string doc,
                         std::function<std::optional<std::string>(Config&, std::string_view)> set,
                         std::function<std::string(const Config&)> get) {
  Parameter<Config> p{std::move(key), std::move(type), std::move(range), std::move(unit), std::move(doc),
                      std::move(set), std::move(get), {}};
  p.check = [](const Config&) { return std::optional<std::string>(); };
  return p;
}

// ---- The table of one configuration struct ---------------------------------------------------

template <class Config>
class ParameterTable {
 public:
  explicit ParameterTable(std::vector<Parameter<Config>> parameters) : parameters_(std::move(parameters)) {
    for (std::size_t i = 0; i < parameters_.size(); ++i) {
      const auto& p = parameters_[i];
      if (p.key.empty() || p.doc.empty() || p.unit.empty() || p.type.empty())
        throw std::logic_error("parameter '" + p.key + "': declare key, type, unit and doc");
      for (std::size_t k = 0; k < i; ++k)
        if (parameters_[k].key == p.key) throw std::logic_error("parameter '" + p.key + "' declared twice");
    }
  }

  const std::vector<Parameter<Config>>& parameters() const { return parameters_; }

  const Parameter<Config>* find(std::string_view key) const {
    for (const auto& p : parameters_)
      if (p.key == key) return &p;
    return nullptr;
  }

  // Parses one value into its field. nullopt, or the error (unknown key, unreadable value, out of
  // range); the config is unchanged then.
  std::optional<ParameterError> set(Config& config, std::string_view key, std::string_view value) const {
    const Parameter<Config>* p = find(key);
    if (!p) return ParameterError{std::string(key), "unknown key"};
    if (auto why = p->set(config, value)) return ParameterError{std::string(key), *why};
    return std::nullopt;
  }

  // The first field outside its declared range.
  std::optional<ParameterError> check(const Config& config) const {
    for (const auto& p : parameters_)
      if (auto why = p.check(config)) return ParameterError{p.key, *why};
    return std::nullopt;
  }

  // Every key with its current value, in declaration order.
  std::vector<std::pair<std::string, std::string>> values(const Config& config) const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& p : parameters_) out.emplace_back(p.key, p.get(config));
    return out;
  }

  // Every key with type, default (the default-constructed struct's value), range, unit and doc.
  std::vector<ParameterInfo> describe(const Config& defaults = Config{}) const {
    std::vector<ParameterInfo> out;
    for (const auto& p : parameters_) out.push_back({p.key, p.type, p.get(defaults), p.range, p.unit, p.doc});
    return out;
  }

 private:
  std::vector<Parameter<Config>> parameters_;
};

}  // namespace pgt::params
