#pragma once
// Static scenery of a SUMO configuration (docs/scenery.md): the polygons and points of interest its
// additional files carry, as plain data in the world frame, and the rules for what is drawn and how
// tall. No libsumo here: simulation.cpp reads the shapes through libsumo after load (SUMO resolves
// geo coordinates, includes and offsets) and fills these structs; the heights table and the reader
// of the `height` attributes SUMO does not keep are pure and tested alone.
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/sim_types.h"

namespace pgt::sim {

// A scenery file that cannot be read, or a height that is no number > 0: the message names the
// file and line (or the polygon's id for a SUMO param) and the key.
class SceneryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Points of interest are drawn as poles of this radius and, unless given, this height.
inline constexpr double kPoiRadiusM = 0.15;
inline constexpr double kPoiHeightM = 3.0;

// The default height of a polygon by its type's category (the part before the first '.', as
// polyconvert writes OSM types: "building.yes" -> "building"), metres: building 8, shop 6 (an OSM
// shop mapped as an area is its building). nullopt: a flat type (landuse, natural, leisure, amenity,
// water, parking, ... anything else), not drawn unless the polygon gives its own height.
std::optional<double> default_polygon_height_m(const std::string& type);

// The `height` attributes the XML gives on <poly> and <poi> elements (SUMO keeps no such attribute),
// by id. Values must parse whole as numbers > 0, else SceneryError "FILE:LINE: <poly id="x">:
// height 'v' is not a number > 0 (metres)". Unreadable or malformed XML: SceneryError with the
// file and line.
struct HeightAttributes {
  std::map<std::string, double> polygons, pois;
};
HeightAttributes read_height_attributes(const std::vector<std::filesystem::path>& files);

// The files a .sumocfg names under the given options (`<net-file value="a.net.xml"/>`,
// `<additional-files value="a.xml, b.xml"/>`: SUMO's comma-separated lists), relative to the
// .sumocfg's folder, in document order; commented-out options do not count. SceneryError when it
// cannot be parsed.
std::vector<std::filesystem::path> sumocfg_files(const std::filesystem::path& sumocfg,
                                                 const std::vector<std::string>& options);
// sumocfg_files(sumocfg, {"additional-files"}): the files that can carry polygons and POIs.
std::vector<std::filesystem::path> sumocfg_additional_files(const std::filesystem::path& sumocfg);

// The files an XML file includes (`<include href="a.xml"/>`, SUMO's route and additional files),
// relative to its folder, in document order. SceneryError when it cannot be parsed.
std::vector<std::filesystem::path> xml_includes(const std::filesystem::path& file);

// A height text ("12", "7.5") as metres, nullopt unless a whole number > 0 and finite.
std::optional<double> parse_height_m(const std::string& text);

}  // namespace pgt::sim
