#pragma once
// SHA-256 (FIPS 180-4) of bytes, as 64 lowercase hex digits: the sensor cache's keys and the
// fingerprints of the files behind them. Incremental: update() any number of times, then hex().
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace pgt::eval {

class Sha256 {
 public:
  Sha256();
  Sha256& update(const void* data, std::size_t size);
  Sha256& update(const std::string& text) { return update(text.data(), text.size()); }
  std::string hex();  // finishes the digest; the object is spent afterwards

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

std::string sha256_hex(const std::string& bytes);
// Throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace pgt::eval
