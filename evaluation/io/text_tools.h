#pragma once
// Small text and external-tool helpers shared by the reports (report.cpp, sweep.cpp, the suite):
// quoting for CSV, gnuplot, the shell and HTML, base64 for embedded images. Programs are started
// through process.h.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pgt::eval {

std::string format(const char* fmt, double value);  // printf-style, one number
std::string csv_field(const std::string& text);     // quoted when it holds , " or a newline
// A gnuplot single-quoted string of display text (titles, labels): quotes doubled, control
// characters (a newline would end the command) as spaces. Never used for paths: gnuplot runs in
// the plot folder and reads files by names of the bench's own making.
std::string gp_quote(const std::string& text);
std::string html_escape(const std::string& text);   // also right for XML attributes and text
std::string read_file(const std::filesystem::path& file);  // throws naming the file
// Writes `text` to `file` through `file`.tmp and a rename (a reader never sees half a file); throws
// std::runtime_error naming the file when it cannot be written.
void write_text_file(const std::filesystem::path& file, const std::string& text);
std::string base64(const std::string& bytes);
// FNV-1a, 64 bit, as 16 hex digits: a stable id for the same text on every machine (sweep and tuning ids).
std::string fnv1a_hex(const std::string& text);

// The one way a file or folder name is made from input (a scenario's name, a SUMO id, a parameter
// value, a metric key): the result is one path component that stays inside the folder it is
// joined to. Letters, digits, '_', '-' and '.' stay; every other byte (a separator '/' or '\\', a
// control character, a space, each byte of a UTF-8 character) becomes '_', and so does a leading
// '.' (no "..", no hidden file); empty text is "_". A result longer than max_bytes is cut and ends
// in '-' and the text's fnv1a_hex, so long names stay distinct and within the file system's 255
// bytes with room for a prefix and an extension (speed_<id>.png). safe_file_name(x) == x says x is
// already such a name.
constexpr std::size_t kMaxFileNameBytes = 128;
std::string safe_file_name(const std::string& text, std::size_t max_bytes = kMaxFileNameBytes);

// Removes the listed files when it goes out of scope (temporary scripts, data, logs).
struct TempFiles {
  std::vector<std::filesystem::path> files;
  ~TempFiles();
  const std::filesystem::path& add(std::filesystem::path f) { return files.emplace_back(std::move(f)); }
};

// gnuplot's PNG terminal at this size: pngcairo where available, else png.
std::string gnuplot_terminal(int width_px, int height_px);

}  // namespace pgt::eval
