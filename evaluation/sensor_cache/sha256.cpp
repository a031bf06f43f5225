#include "evaluation/sensor_cache/sha256.h"

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace pgt::eval {
namespace {

struct ContextFree {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};

// Feeds `read(buffer, size) -> bytes read` into one digest until it returns 0.
template <typename Read>
std::string digest(Read read) {
  std::unique_ptr<EVP_MD_CTX, ContextFree> ctx(EVP_MD_CTX_new());
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("sha256: no digest");
  std::array<char, 1 << 16> buffer;
  for (std::size_t n; (n = read(buffer.data(), buffer.size())) > 0;)
    if (EVP_DigestUpdate(ctx.get(), buffer.data(), n) != 1) throw std::runtime_error("sha256: update failed");
  std::array<unsigned char, EVP_MAX_MD_SIZE> md;
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(ctx.get(), md.data(), &size) != 1) throw std::runtime_error("sha256: final failed");
  static const char* const kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += {kHex[md[i] >> 4], kHex[md[i] & 15]};
  return hex;
}

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  std::size_t offset = 0;
  return digest([&](char* out, std::size_t size) {
    const std::size_t n = std::min(size, bytes.size() - offset);
    std::copy_n(bytes.data() + offset, n, out);
    offset += n;
    return n;
  });
}

std::string sha256_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::string result = digest([&](char* out, std::size_t size) {
    in.read(out, static_cast<std::streamsize>(size));
    return static_cast<std::size_t>(in.gcount());
  });
  if (in.bad()) throw std::runtime_error(file.string() + ": cannot read");
  return result;
}

}  // namespace pgt::eval
