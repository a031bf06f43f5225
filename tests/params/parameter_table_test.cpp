#include "params/parameter_table.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pgt::params {
namespace {

// One parse case: the text, whether it parses, and a piece of the value's text or the error.
struct Case {
  std::string text;
  bool ok;
  std::string expect;  // the value's text when ok, else a piece of the message
};

template <class T>
void run_cases(const std::vector<Case>& cases) {
  for (const auto& c : cases) {
    std::string why;
    const std::optional<T> value = parse_value<T>(c.text, why);
    EXPECT_EQ(value.has_value(), c.ok) << "'" << c.text << "': " << why;
    if (value && c.ok) {
      EXPECT_EQ(format_value(*value), c.expect) << c.text;
    }
    if (!value && !c.ok) {
      EXPECT_NE(why.find(c.expect), std::string::npos) << c.text << ": " << why;
    }
  }
}

TEST(ParseValue, SignedIntegers) {
  run_cases<int>({{"0", true, "0"},
                  {"-17", true, "-17"},
                  {"2147483647", true, "2147483647"},
                  {"-2147483648", true, "-2147483648"},
                  {"2147483648", false, "does not fit a 32-bit integer"},
                  {"-2147483649", false, "does not fit a 32-bit integer"},
                  {"1.5", false, "expected an integer"},
                  {"1e3", false, "expected an integer"},
                  {"", false, "expected an integer"},
                  {" 3", false, "expected an integer"},
                  {"3 ", false, "expected an integer"},
                  {"0x10", false, "expected an integer"},
                  {"twelve", false, "expected an integer, got 'twelve'"}});
}

TEST(ParseValue, UnsignedSixtyFourBitSeeds) {
  run_cases<std::uint64_t>({{"0", true, "0"},
                            {"2147483648", true, "2147483648"},
                            {"1099511627776", true, "1099511627776"},  // 2^40
                            {"18446744073709551615", true, "18446744073709551615"},
                            {"18446744073709551616", false, "does not fit an unsigned 64-bit integer"},
                            {"99999999999999999999999", false, "does not fit"},
                            {"-1", false, "must not be negative"},
                            {"-0", false, "must not be negative"},
                            {"1.0", false, "expected an integer"}});
}

TEST(ParseValue, Reals) {
  run_cases<double>({{"0.1", true, "0.1"},
                     {"-2.5e-3", true, "-0.0025"},
                     {"1e300", true, "1e+300"},
                     {"3", true, "3"},
                     {"1e999", false, "finite"},
                     {"inf", false, "finite"},
                     {"nan", false, "finite"},
                     {"0.1x", false, "expected a number"},
                     {"", false, "expected a number"},
                     {"one", false, "expected a number, got 'one'"}});
  run_cases<float>({{"0.8", true, "0.8"}, {"1e39", false, "finite"}});
}

TEST(ParseValue, BoolSpellings) {
  for (const char* yes : {"true", "1", "yes", "on"}) {
    std::string why;
    EXPECT_EQ(parse_value<bool>(yes, why), std::optional<bool>(true)) << yes;
  }
  for (const char* no : {"false", "0", "no", "off"}) {
    std::string why;
    EXPECT_EQ(parse_value<bool>(no, why), std::optional<bool>(false)) << no;
  }
  run_cases<bool>({{"True", false, "expected true or false"}, {"2", false, "expected true or false"}, {"", false, "got ''"}});
}

TEST(Range, BoundsAndRules) {
  struct RangeCase {
    const char* text;
    double value;
    bool inside;
    const char* rule;
  };
  const std::vector<RangeCase> cases = {
      {"(0, inf)", 0.0, false, "must be > 0"},        {"(0, inf)", 1e-300, true, "must be > 0"},
      {"[0, inf)", 0.0, true, "must be >= 0"},        {"(-inf, 10]", 10.0, true, "must be <= 10"},
      {"(-inf, 10)", 10.0, false, "must be < 10"},    {"[0, 0.5)", 0.5, false, "must be in [0, 0.5)"},
      {"[1, 65535]", 65535, true, "must be in [1, 65535]"}, {"(-inf, inf)", 1e308, true, "must be in (-inf, inf)"},
  };
  for (const auto& c : cases) {
    const Range r(c.text);
    EXPECT_EQ(r.contains(c.value), c.inside) << c.text << " " << c.value;
    EXPECT_EQ(r.rule(), c.rule) << c.text;
  }
  EXPECT_THROW(Range("0..1"), std::logic_error);
  EXPECT_THROW(Range("[a, 1]"), std::logic_error);
}

enum class Mode { kFast, kExact };

struct Inner {
  int rows = 4;
};

struct Demo {
  Inner grid;
  int count = 3;
  unsigned narrow = 7;
  std::uint64_t seed = 1;
  double sigma = 0.25;
  float gain = 1.5f;
  bool on = true;
  Mode mode = Mode::kExact;
  std::optional<double> cx;
};

const ParameterTable<Demo>& demo_table() {
  static const ParameterTable<Demo> table({
      number("demo.grid.rows", &Demo::grid, &Inner::rows, "(0, inf)", "cells", "rows"),
      number("demo.count", &Demo::count, "[1, 10]", "particles", "a count"),
      number("demo.narrow", &Demo::narrow, "[0, inf)", "-", "an unsigned 32-bit field"),
      number("demo.seed", &Demo::seed, "[0, inf)", "-", "a seed"),
      number("demo.sigma", &Demo::sigma, "[0, 1)", "m", "a sigma"),
      number("demo.gain", &Demo::gain, "(0, inf)", "-", "a float"),
      flag("demo.on", &Demo::on, "a switch"),
      choice<Demo, Mode>("demo.mode", &Demo::mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}}, "a mode"),
      optional_number("demo.cx", &Demo::cx, "[0, inf)", "px", "optional"),
  });
  return table;
}

TEST(ParameterTable, SetParsesChecksTheRangeAndLeavesTheFieldOnError) {
  struct SetCase {
    const char* key;
    const char* value;
    const char* error;  // nullptr: accepted
  };
  const std::vector<SetCase> cases = {
      {"demo.grid.rows", "12", nullptr},
      {"demo.grid.rows", "0", "demo.grid.rows: must be > 0, got 0"},
      {"demo.count", "10", nullptr},
      {"demo.count", "11", "demo.count: must be in [1, 10], got 11"},
      {"demo.count", "99999999999", "does not fit a 32-bit integer"},
      {"demo.narrow", "-1", "demo.narrow: must not be negative (an unsigned 32-bit integer)"},
      {"demo.narrow", "4294967296", "does not fit an unsigned 32-bit integer"},
      {"demo.seed", "1099511627776", nullptr},
      {"demo.seed", "-1", "demo.seed: must not be negative"},
      {"demo.sigma", "1", "demo.sigma: must be in [0, 1), got 1"},
      {"demo.sigma", "0.5", nullptr},
      {"demo.gain", "0", "must be > 0"},
      {"demo.on", "off", nullptr},
      {"demo.on", "maybe", "expected true or false"},
      {"demo.mode", "fast", nullptr},
      {"demo.mode", "slow", "demo.mode: expected fast or exact, got 'slow'"},
      {"demo.cx", "3.5", nullptr},
      {"demo.cx", "-3", "must be >= 0"},
      {"demo.nope", "1", "demo.nope: unknown key"},
  };
  Demo d;
  for (const auto& c : cases) {
    const Demo before = d;
    const auto error = demo_table().set(d, c.key, c.value);
    if (!c.error) {
      EXPECT_FALSE(error.has_value()) << c.key << "=" << c.value << ": " << error->text();
      continue;
    }
    ASSERT_TRUE(error.has_value()) << c.key << "=" << c.value;
    EXPECT_NE(error->text().find(c.error), std::string::npos) << error->text();
    EXPECT_EQ(demo_table().values(d), demo_table().values(before)) << "a refused value changes nothing";
  }
  EXPECT_EQ(d.grid.rows, 12);
  EXPECT_EQ(d.seed, 1099511627776ull);
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.mode, Mode::kFast);
  EXPECT_EQ(d.cx, std::optional<double>(3.5));
  EXPECT_FALSE(demo_table().set(d, "demo.cx", "auto").has_value());
  EXPECT_FALSE(d.cx.has_value());
}

TEST(ParameterTable, ListsValuesAndDescribesDefaults) {
  Demo d;
  d.count = 5;
  const auto values = demo_table().values(d);
  ASSERT_EQ(values.size(), 9u);
  EXPECT_EQ(values[0], (std::pair<std::string, std::string>{"demo.grid.rows", "4"}));
  EXPECT_EQ(values[1], (std::pair<std::string, std::string>{"demo.count", "5"}));
  EXPECT_EQ(values[5].second, "1.5");
  EXPECT_EQ(values[7].second, "exact");
  EXPECT_EQ(values[8].second, "auto");
  for (const auto& [key, value] : values) {  // every listed value reads back
    Demo copy;
    EXPECT_FALSE(demo_table().set(copy, key, value).has_value()) << key << "=" << value;
  }
  const auto infos = demo_table().describe();
  ASSERT_EQ(infos.size(), 9u);
  EXPECT_EQ(infos[1].key, "demo.count");
  EXPECT_EQ(infos[1].type, "int");
  EXPECT_EQ(infos[1].default_value, "3");  // the member's initializer
  EXPECT_EQ(infos[1].range, "[1, 10]");
  EXPECT_EQ(infos[1].unit, "particles");
  EXPECT_EQ(infos[1].doc, "a count");
  EXPECT_EQ(infos[3].type, "uint64");
  EXPECT_EQ(infos[6].type, "bool");
  EXPECT_EQ(infos[7].range, "fast|exact");
}

TEST(ParameterTable, CheckFindsAFieldOutsideItsRange) {
  Demo d;
  EXPECT_FALSE(demo_table().check(d).has_value());
  d.sigma = 2.0;
  const auto error = demo_table().check(d);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->key, "demo.sigma");
  EXPECT_EQ(error->text(), "demo.sigma: must be in [0, 1), got 2");
}

TEST(ParameterTable, RefusesIncompleteOrRepeatedDeclarations) {
  EXPECT_THROW(ParameterTable<Demo>({number("demo.count", &Demo::count, "[1, 10]", "", "no unit")}), std::logic_error);
  EXPECT_THROW(ParameterTable<Demo>({number("demo.count", &Demo::count, "[1, 10]", "-", "")}), std::logic_error);
  EXPECT_THROW(ParameterTable<Demo>({number("demo.count", &Demo::count, "[1, 10]", "-", "a"),
                                     number("demo.count", &Demo::count, "[1, 10]", "-", "b")}),
               std::logic_error);
}

}  // namespace
}  // namespace pgt::params
