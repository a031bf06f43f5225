#include "params/registry.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace pgt::params {
namespace {

// Two stages' configs in one bundle, as the evaluation's Scenario gathers them.
struct Engine {
  int cylinders = 4;
  double bore_m = 0.08;
};
struct Wheels {
  int count = 4;
};
std::optional<ParameterError> validate(const Wheels& w) {
  if (w.count % 2 != 0) return ParameterError{"wheels.count", "must be even"};
  return std::nullopt;
}
struct Car {
  std::string name = "car";
  Engine engine;
  Wheels wheels;
};

const ParameterTable<Car>& car_parameters() {
  static const ParameterTable<Car> table({custom<Car>(
      "name", "text", "", "-", "the car's name",
      [](Car& c, std::string_view v) -> std::optional<std::string> {
        c.name = std::string(v);
        return std::nullopt;
      },
      [](const Car& c) { return c.name; })});
  return table;
}
const ParameterTable<Engine>& engine_parameters() {
  static const ParameterTable<Engine> table({
      number("engine.cylinders", &Engine::cylinders, "[1, 16]", "-", "cylinders"),
      number("engine.bore_m", &Engine::bore_m, "(0, 1)", "m", "bore"),
  });
  return table;
}
const ParameterTable<Wheels>& wheel_parameters() {
  static const ParameterTable<Wheels> table({number("wheels.count", &Wheels::count, "[2, 18]", "-", "wheels")});
  return table;
}

const Registry<Car>& registry() {
  using R = Registry<Car>;
  static const R r({
      R::own("", car_parameters()),
      R::table("engine.", engine_parameters(), &Car::engine),
      R::table("wheels.", wheel_parameters(), &Car::wheels, true, &validate),
  });
  return r;
}

TEST(Registry, SetsAKeyStraightIntoItsConfig) {
  Car car;
  EXPECT_FALSE(registry().set(car, "engine.cylinders", "6"));
  EXPECT_FALSE(registry().set(car, "wheels.count", "6"));
  EXPECT_FALSE(registry().set(car, "name", "van"));
  EXPECT_EQ(car.engine.cylinders, 6);
  EXPECT_EQ(car.wheels.count, 6);
  EXPECT_EQ(car.name, "van");
}

TEST(Registry, RefusesUnknownKeysAndBadValuesLeavingTheBundleAlone) {
  Car car;
  const auto unknown = registry().set(car, "engine.valves", "4");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->text(), "engine.valves: unknown key");
  // A key of another table under the wrong prefix is not found either.
  EXPECT_TRUE(registry().set(car, "count", "4"));
  const auto range = registry().set(car, "engine.cylinders", "40");
  ASSERT_TRUE(range);
  EXPECT_EQ(range->text(), "engine.cylinders: must be in [1, 16], got 40");
  EXPECT_EQ(car.engine.cylinders, 4);
}

TEST(Registry, ChecksEveryConfigInOrderWithItsOwnRules) {
  Car car;
  EXPECT_FALSE(registry().check(car));
  car.wheels.count = 3;  // in range, odd: the config's validate() says so
  ASSERT_TRUE(registry().check(car));
  EXPECT_EQ(registry().check(car)->text(), "wheels.count: must be even");
  car.engine.bore_m = 2;  // the earlier table's range check comes first
  EXPECT_EQ(registry().check(car)->key, "engine.bore_m");
}

TEST(Registry, ListsAndDescribesTableByTable) {
  const auto values = registry().values(Car{});
  ASSERT_EQ(values.size(), 3u);  // the bundle's own table is not listed
  EXPECT_EQ(values[0].first, "engine.cylinders");
  EXPECT_EQ(values[2].second, "4");
  const auto infos = registry().describe();
  ASSERT_EQ(infos.size(), 4u);
  EXPECT_EQ(infos[0].key, "name");
  EXPECT_EQ(infos[2].default_value, "0.08");
}

// Rules between tables: one checked as its keys are set (the setting that crosses it is named),
// one checked with the rest once every setting is in.
const Registry<Car>& registry_with_rules() {
  using R = Registry<Car>;
  static const R r({
      R::table("engine.", engine_parameters(), &Car::engine),
      R::table("wheels.", wheel_parameters(), &Car::wheels),
      R::rule(
          [](const Car& c) -> std::optional<ParameterError> {
            if (c.engine.cylinders * c.wheels.count > 48) return ParameterError{"engine.cylinders", "too much car"};
            return std::nullopt;
          },
          {"engine.", "wheels."}),
      R::rule([](const Car& c) -> std::optional<ParameterError> {
        if (c.wheels.count > c.engine.cylinders * 2) return ParameterError{"wheels.count", "more wheels than 2 x cylinders"};
        return std::nullopt;
      }),
  });
  return r;
}

TEST(Registry, ARuleWatchingKeysIsCheckedAsEachIsSetUnderThatKey) {
  Car car;
  EXPECT_FALSE(registry_with_rules().set(car, "engine.cylinders", "12"));  // 12 x 4 = 48
  const auto error = registry_with_rules().set(car, "wheels.count", "6");
  ASSERT_TRUE(error);
  EXPECT_EQ(error->text(), "wheels.count: too much car");
  EXPECT_EQ(car.wheels.count, 4);  // unchanged
  EXPECT_FALSE(registry_with_rules().check(car));
  car.wheels.count = 6;             // not through set(): check() leaves the watching rule alone
  EXPECT_FALSE(registry_with_rules().check(car));
  EXPECT_TRUE(registry_with_rules().describe().size() == 3u);  // rules declare no keys
}

TEST(Registry, ARuleWithoutKeysIsCheckedOnceEverySettingIsIn) {
  Car car;
  // Set in an order that passes through a state the rule refuses: only the end state counts.
  EXPECT_FALSE(registry_with_rules().set(car, "engine.cylinders", "1"));
  EXPECT_FALSE(registry_with_rules().set(car, "wheels.count", "6"));
  ASSERT_TRUE(registry_with_rules().check(car));
  EXPECT_EQ(registry_with_rules().check(car)->text(), "wheels.count: more wheels than 2 x cylinders");
  EXPECT_FALSE(registry_with_rules().set(car, "engine.cylinders", "3"));
  EXPECT_FALSE(registry_with_rules().check(car));
}

TEST(Registry, RefusesAKeyInTwoTablesOrOutsideItsPrefix) {
  using R = Registry<Car>;
  EXPECT_THROW(R({R::table("engine.", engine_parameters(), &Car::engine), R::table("", engine_parameters(), &Car::engine)}),
               std::logic_error);
  EXPECT_THROW(R({R::table("wheels.", engine_parameters(), &Car::engine)}), std::logic_error);
}

}  // namespace
}  // namespace pgt::params
