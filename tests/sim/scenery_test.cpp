// The scenery of a SUMO configuration (sim/scenery.h): the heights table, the `height` attributes
// SUMO does not keep, and what Simulation reads through libsumo on the test configuration
// tests/data/scenery (built into PGT_BINARY_DIR/test_data/scenery). Also: actors' sizes are their
// vTypes' (a truck is a truck).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/scenery.h"
#include "sim/simulation.h"

namespace pgt::sim {
namespace {
namespace fs = std::filesystem;

const fs::path kSceneryConfig = fs::path(PGT_BINARY_DIR) / "test_data" / "scenery" / "scenery.sumocfg";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PGT_BINARY_DIR) / "test_tmp" / "sim_scenery" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

TEST(SceneryHeights, DefaultsByTypeCategory) {
  EXPECT_EQ(default_polygon_height_m("building"), 8.0);
  EXPECT_EQ(default_polygon_height_m("building.yes"), 8.0);
  EXPECT_EQ(default_polygon_height_m("Building.retail"), 8.0);
  EXPECT_EQ(default_polygon_height_m("shop.mall"), 6.0);
  for (const char* flat : {"landuse.grass", "natural.water", "leisure.park", "amenity.parking", "water", "", "buildings"})
    EXPECT_FALSE(default_polygon_height_m(flat)) << flat;
}

TEST(SceneryHeights, ParseOnlyWholePositiveNumbers) {
  EXPECT_EQ(parse_height_m("12"), 12.0);
  EXPECT_EQ(parse_height_m(" 7.5 "), 7.5);
  for (const char* bad : {"", "0", "-3", "12m", "abc", "nan", "inf"}) EXPECT_FALSE(parse_height_m(bad)) << bad;
}

TEST(SceneryHeights, AttributesByIdAndBadValuesNameFileLineAndKey) {
  const fs::path dir = scratch("attributes");
  write(dir / "a.xml",
        "<additional>\n  <poly id=\"p1\" height=\"12.5\" shape=\"0,0 1,0 1,1\"/>\n"
        "  <poi id=\"q\" x=\"1\" y=\"2\" height=\"4\"/>\n  <poly id=\"p2\" shape=\"0,0 1,0 1,1\"/>\n</additional>\n");
  const HeightAttributes h = read_height_attributes({dir / "a.xml"});
  EXPECT_EQ(h.polygons.size(), 1u);
  EXPECT_EQ(h.polygons.at("p1"), 12.5);
  EXPECT_EQ(h.pois.at("q"), 4.0);

  write(dir / "bad.xml", "<additional>\n\n  <poly id=\"b\" height=\"tall\" shape=\"0,0 1,0 1,1\"/>\n</additional>\n");
  try {
    read_height_attributes({dir / "bad.xml"});
    FAIL() << "no error";
  } catch (const SceneryError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.xml").string() +
                                         ":3: <poly id=\"b\">: height 'tall' is not a number > 0 (metres)");
  }
  write(dir / "broken.xml", "<additional>\n<poly id=\"b\"\n</additional>\n");
  EXPECT_THROW(read_height_attributes({dir / "broken.xml"}), SceneryError);
  EXPECT_THROW(read_height_attributes({dir / "missing.xml"}), SceneryError);
}

TEST(SceneryHeights, AdditionalFilesOfASumocfgRelativeToIt) {
  const fs::path dir = scratch("sumocfg");
  write(dir / "x.sumocfg",
        "<configuration><input><net-file value=\"n.net.xml\"/>"
        "<additional-files value=\"a.add.xml, sub/b.xml,/abs/c.xml\"/></input></configuration>");
  EXPECT_EQ(sumocfg_additional_files(dir / "x.sumocfg"),
            (std::vector<fs::path>{dir / "a.add.xml", dir / "sub/b.xml", fs::path("/abs/c.xml")}));
  write(dir / "none.sumocfg", "<configuration><input><net-file value=\"n.net.xml\"/></input></configuration>");
  EXPECT_TRUE(sumocfg_additional_files(dir / "none.sumocfg").empty());
}

TEST(SimulationScenery, PolygonsAndPoisOfTheConfiguration) {
  SimulationConfig config;
  config.sumocfg = kSceneryConfig;
  config.ego_id = "ego";
  Simulation sim(config);
  const Scenery& s = sim.scenery();
  // lawn (landuse) is flat: not drawn; house#1 repeats the house's outline: drawn once, as the
  // taller house. Polygons in id order.
  ASSERT_EQ(s.polygons.size(), 3u);
  EXPECT_EQ(s.polygons[0].id, "house");
  EXPECT_EQ(s.polygons[0].type, "building");
  EXPECT_EQ(s.polygons[0].height_m, 12.0);  // the XML attribute
  // The closing point is dropped: a ring of the four corners, as written.
  ASSERT_EQ(s.polygons[0].outline.size(), 4u);
  EXPECT_EQ(s.polygons[0].outline[0], Eigen::Vector2d(60, -8));
  EXPECT_EQ(s.polygons[0].outline[2], Eigen::Vector2d(72, -20));
  EXPECT_EQ(s.polygons[1].id, "shed");
  EXPECT_EQ(s.polygons[1].height_m, 8.0);   // building's default
  EXPECT_EQ(s.polygons[2].id, "tower");
  EXPECT_EQ(s.polygons[2].height_m, 20.0);  // the SUMO param beats the attribute (15)
  ASSERT_EQ(s.poles.size(), 1u);
  EXPECT_EQ(s.poles[0].id, "lamp");
  EXPECT_EQ(s.poles[0].position, Eigen::Vector2d(45, 6));
  EXPECT_EQ(s.poles[0].height_m, 4.0);
  EXPECT_EQ(s.poles[0].radius_m, kPoiRadiusM);
  // Keys first, unique, and every frame lists them; actors' keys are different.
  const std::vector<int> keys = s.keys();
  EXPECT_EQ(keys, (std::vector<int>{1, 2, 3, 4}));
  const Frame f = sim.next();
  EXPECT_EQ(f.scenery_keys, keys);
  for (const Actor& a : f.actors) EXPECT_FALSE(std::binary_search(keys.begin(), keys.end(), a.key)) << a.id;
}

TEST(SimulationScenery, ActorSizesAreTheirVTypes) {
  SimulationConfig config;
  config.sumocfg = kSceneryConfig;
  config.ego_id = "ego";
  Simulation sim(config);
  const Frame f = sim.next();
  const auto find = [&](const std::string& id) {
    const auto it = std::find_if(f.actors.begin(), f.actors.end(), [&](const Actor& a) { return a.id == id; });
    EXPECT_NE(it, f.actors.end()) << id;
    return *it;
  };
  const Actor car = find("car"), truck = find("truck");
  EXPECT_EQ(car.subtype, "car");
  EXPECT_EQ(truck.subtype, "truck");
  EXPECT_DOUBLE_EQ(car.length_m, 4.5);
  EXPECT_DOUBLE_EQ(car.width_m, 1.8);
  EXPECT_DOUBLE_EQ(car.height_m, 1.5);
  EXPECT_DOUBLE_EQ(truck.length_m, 12.0);
  EXPECT_DOUBLE_EQ(truck.width_m, 2.5);
  EXPECT_DOUBLE_EQ(truck.height_m, 3.6);
  EXPECT_DOUBLE_EQ(f.ego.length_m, 4.5);
}

TEST(SimulationScenery, BadHeightParamIsOneErrorNamingTheIdAndKey) {
  const fs::path dir = scratch("bad_param");
  write(dir / "bad.poly.xml",
        "<additional><poly id=\"h\" type=\"building\" shape=\"60,-8 72,-8 72,-20\">"
        "<param key=\"height\" value=\"-2\"/></poly></additional>\n");
  const fs::path data = kSceneryConfig.parent_path();
  write(dir / "bad.sumocfg", "<configuration><input><net-file value=\"" + (data / "scenery.net.xml").string() +
                                 "\"/><route-files value=\"" + (data / "scenery.rou.xml").string() +
                                 "\"/><additional-files value=\"bad.poly.xml\"/></input></configuration>");
  SimulationConfig config;
  config.sumocfg = dir / "bad.sumocfg";
  try {
    Simulation sim(config);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "bad.sumocfg").string() + ": polygon 'h': param height '-2' is not a number > 0 (metres)");
  }
}

}  // namespace
}  // namespace pgt::sim
