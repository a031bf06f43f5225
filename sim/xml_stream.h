#pragma once
// Feeding one XML file to an expat parser, for the readers of SUMO's files in sim/ (sumo_outputs,
// sumo_staging): one loop, one message for a malformed file.
#include <expat.h>

#include <filesystem>
#include <istream>
#include <stdexcept>
#include <string>

namespace pgt::sim {

// Parses all of `in` in 64 KiB chunks. After each chunk, a non-empty `*refused` (set by a handler)
// is thrown as it is; a parse error is thrown as "<file>:<line>: not well-formed XML (<why>)".
inline void parse_xml_stream(XML_Parser parser, std::istream& in, const std::filesystem::path& file,
                             const std::string* refused = nullptr) {
  char buffer[1 << 16];
  while (true) {
    in.read(buffer, sizeof buffer);
    const auto n = static_cast<int>(in.gcount());
    const bool last = n < static_cast<int>(sizeof buffer);
    const bool ok = XML_Parse(parser, buffer, n, last) != XML_STATUS_ERROR;
    if (refused && !refused->empty()) throw std::runtime_error(*refused);
    if (!ok)
      throw std::runtime_error(file.string() + ":" + std::to_string(XML_GetCurrentLineNumber(parser)) +
                               ": not well-formed XML (" + XML_ErrorString(XML_GetErrorCode(parser)) + ")");
    if (last) return;
  }
}

}  // namespace pgt::sim
