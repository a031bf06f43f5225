#pragma once
// A JSON file the bench wrote, read whole (sweep and tune plans, point and trial records,
// summary.json; metrics.json through report/metrics_reader.h). Header only: nlohmann-json is
// included by the rooms that read JSON, never by eval_io's own sources.
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace pgt::eval {

// The parsed document. Throws std::runtime_error "FILE: cannot read" when the file cannot be
// opened, and nlohmann's exception when it is not JSON (Json::parse_error; out_of_range for a
// number beyond double's range), so each caller can say what the file should have been.
template <typename Json = nlohmann::ordered_json>
Json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  return Json::parse(in);
}

}  // namespace pgt::eval
