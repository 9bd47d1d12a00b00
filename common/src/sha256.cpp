#include "sph/sha256.hpp"

#include <openssl/evp.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace sph {
namespace {

std::runtime_error unreadable(const std::filesystem::path& file) {
  return std::runtime_error("cannot read " + file.string() +
                            (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
}

}  // namespace

void Sha256::Free::operator()(void* ctx) const {
  EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx));
}

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_.get()), EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("sha256: cannot initialise OpenSSL's digest");
}

void Sha256::update(std::string_view bytes) {
  if (EVP_DigestUpdate(static_cast<EVP_MD_CTX*>(ctx_.get()), bytes.data(), bytes.size()) != 1)
    throw std::runtime_error("sha256: update failed");
}

std::string Sha256::hex() {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  if (EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_.get()), md.data(), &n) != 1)
    throw std::runtime_error("sha256: final failed");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += kHex[md[i] >> 4];
    out += kHex[md[i] & 15];
  }
  return out;
}

std::string sha256_hex(std::string_view bytes) {
  Sha256 d;
  d.update(bytes);
  return d.hex();
}

void hash_file_prefix(Sha256& digest, const std::filesystem::path& file, std::uintmax_t limit) {
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw unreadable(file);
  std::array<char, 1 << 16> block{};
  while (limit > 0 && in) {
    const auto want = static_cast<std::streamsize>(std::min<std::uintmax_t>(block.size(), limit));
    in.read(block.data(), want);
    const auto got = in.gcount();
    digest.update(std::string_view(block.data(), static_cast<std::size_t>(got)));
    limit -= static_cast<std::uintmax_t>(got);
  }
  if (limit > 0) throw std::runtime_error("cannot read all of " + file.string());
}

std::string sha256_file(const std::filesystem::path& file) {
  Sha256 d;
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw unreadable(file);
  std::array<char, 1 << 16> block{};
  while (in) {
    in.read(block.data(), block.size());
    d.update(std::string_view(block.data(), static_cast<std::size_t>(in.gcount())));
  }
  if (in.bad()) throw unreadable(file);
  return d.hex();
}

}  // namespace sph
