// The rooms' includes point one way (docs/architecture.md): read from the sources themselves, so a
// new include that runs up a floor, or a cycle between two rooms, fails here with its file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The room of a path below the project root: "evaluation/<room>", "tracker/<stage>", or its top folder.
std::string room_of(const std::string& path) {
  const auto first = path.find('/');
  if (first == std::string::npos) return "";
  const std::string top = path.substr(0, first);
  if (top == "evaluation" || top == "tracker") {
    const auto second = path.find('/', first + 1);
    return second == std::string::npos ? "" : path.substr(0, second);
  }
  return top;
}

struct Include {
  std::string file;  // the including file, relative to the root
  int line = 0;
  std::string from, to;  // rooms
};

std::vector<Include> project_includes() {
  const fs::path root = PGT_SOURCE_DIR;
  std::vector<Include> out;
  for (const char* top : {"params", "sim", "render", "tracker", "evaluation"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), root).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      for (int line = 1; std::getline(in, text); ++line) {
        if (text.rfind("#include \"", 0) != 0) continue;
        const std::string target = text.substr(10, text.find('"', 10) - 10);
        const std::string to = room_of(target), from = room_of(file);
        if (!to.empty() && to != from) out.push_back({file, line, from, to});
      }
    }
  }
  return out;
}

// Lower floors first; a room may include only rooms on floors below its own.
int floor_of(const std::string& room) {
  static const std::vector<std::vector<std::string>> floors = {
      {"params"},
      {"tracker/grid", "sim", "render"},
      {"tracker/stereo", "tracker/reconstruction"},
      {"tracker/objects"},
      {"evaluation/io", "evaluation/stats"},
      {"evaluation/scenario"},
      {"evaluation/pipeline"},
      {"evaluation/sensor_cache", "evaluation/metrics"},
      {"evaluation/report"},
      {"evaluation/run", "evaluation/compare"},
      {"evaluation/suite", "evaluation/sweep"},
      {"evaluation/tune"},
      {"evaluation/cli"},
  };
  for (std::size_t f = 0; f < floors.size(); ++f)
    if (std::find(floors[f].begin(), floors[f].end(), room) != floors[f].end()) return static_cast<int>(f);
  return -1;
}

TEST(Rooms, EveryRoomHasAFloor) {
  std::set<std::string> unknown;
  for (const Include& i : project_includes())
    for (const std::string& room : {i.from, i.to})
      if (floor_of(room) < 0) unknown.insert(room);
  EXPECT_TRUE(unknown.empty()) << "rooms missing from the floors in this test and docs/architecture.md: "
                               << *unknown.begin();
}

TEST(Rooms, IncludesPointDownOnly) {
  const std::vector<Include> includes = project_includes();
  ASSERT_GT(includes.size(), 100u);  // the walk found the sources
  for (const Include& i : includes) {
    const int from = floor_of(i.from), to = floor_of(i.to);
    if (from < 0 || to < 0) continue;  // EveryRoomHasAFloor names it
    EXPECT_LT(to, from) << i.file << ":" << i.line << ": " << i.from << " includes " << i.to
                        << ", which is not on a floor below it";
  }
}

}  // namespace
