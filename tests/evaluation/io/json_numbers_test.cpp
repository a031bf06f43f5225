// evaluation/io/json_numbers.h: whole numbers from JSON, without nlohmann's casts.
#include "evaluation/io/json_numbers.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace pgt::eval {
namespace {

using nlohmann::json;

TEST(WholeNumber, TakesIntegersWithinTheTypesRange) {
  EXPECT_EQ(whole_number<int>(json::parse("1")), 1);
  EXPECT_EQ(whole_number<int>(json::parse("-7")), -7);
  EXPECT_EQ(whole_number<int>(json::parse("2147483647")), 2147483647);
  EXPECT_EQ(whole_number<int>(json::parse("-2147483648")), -2147483647 - 1);
  EXPECT_EQ(whole_number<std::uint64_t>(json::parse("18446744073709551615")), 18446744073709551615u);
  EXPECT_EQ(whole_number<std::uint32_t>(json(4294967295u)), 4294967295u);
  EXPECT_EQ(whole_number<int>(json(static_cast<std::int64_t>(12))), 12);  // a signed value set in code
}

TEST(WholeNumber, RefusesFloatsOutOfRangeAndOtherTypes) {
  // What fuzz_sweep_plan fed the plan reader: a cast of these is undefined.
  EXPECT_EQ(whole_number<int>(json::parse("1.88889e37")), std::nullopt);
  EXPECT_EQ(whole_number<std::uint64_t>(json::parse("8.9e111")), std::nullopt);
  EXPECT_EQ(whole_number<int>(json::parse("1.0")), std::nullopt);  // written as a float: not whole here
  EXPECT_EQ(whole_number<int>(json::parse("2147483648")), std::nullopt);
  EXPECT_EQ(whole_number<int>(json::parse("-2147483649")), std::nullopt);
  EXPECT_EQ(whole_number<std::uint64_t>(json::parse("-1")), std::nullopt);
  EXPECT_EQ(whole_number<std::uint32_t>(json::parse("4294967296")), std::nullopt);
  EXPECT_EQ(whole_number<int>(json::parse("\"3\"")), std::nullopt);
  EXPECT_EQ(whole_number<int>(json()), std::nullopt);
  EXPECT_EQ(whole_number<int>(json::parse("true")), std::nullopt);
}

TEST(WholeNumber, RequireNamesWhatAndTheRange) {
  EXPECT_EQ(require_whole_number<int>(json::parse("5"), "frames"), 5);
  try {
    require_whole_number<int>(json::parse("1e300"), "frames");
    FAIL() << "no throw";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "frames: expected a whole number from -2147483648 to 2147483647");
  }
}

}  // namespace
}  // namespace pgt::eval
