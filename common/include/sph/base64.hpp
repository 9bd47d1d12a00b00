// Base64 (RFC 4648, standard alphabet, padded) through OpenSSL's EVP encoder: how file bytes
// travel inside JSON (snapshot.read, result.read).
#pragma once

#include <string>
#include <string_view>

namespace sph {

std::string base64_encode(std::string_view bytes);
// Throws std::invalid_argument on a character outside the alphabet (whitespace included) or a
// bad length or padding.
std::string base64_decode(std::string_view text);

}  // namespace sph
