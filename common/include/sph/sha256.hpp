// SHA-256 through OpenSSL's EVP interface, as lower-case hex: how the server lists files and the
// client verifies what it downloaded. Fed in pieces, or of a whole string or file at once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace sph {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  // The digest of everything fed so far; the object is spent afterwards.
  std::string hex();

 private:
  struct Free {
    void operator()(void* ctx) const;
  };
  std::unique_ptr<void, Free> ctx_;
};

std::string sha256_hex(std::string_view bytes);
// Of a whole file, read in blocks. Throws std::runtime_error (with the errno text) when unreadable.
std::string sha256_file(const std::filesystem::path& file);
// The first `limit` bytes of `file` fed into `digest`; throws std::runtime_error when unreadable.
void hash_file_prefix(Sha256& digest, const std::filesystem::path& file, std::uintmax_t limit);

}  // namespace sph
