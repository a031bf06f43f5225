#pragma once
// SHA-256 of bytes, as 64 lowercase hex digits (OpenSSL's libcrypto, EVP interface): the sensor
// cache's keys and the fingerprints of the files behind them. OpenSSL stays in sha256.cpp.
#include <filesystem>
#include <string>

namespace pgt::eval {

std::string sha256_hex(const std::string& bytes);
// Throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace pgt::eval
