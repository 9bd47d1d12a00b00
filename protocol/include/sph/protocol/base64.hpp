// Base64 (RFC 4648, standard alphabet, padded): how snapshot and result bytes travel inside
// JSON. The one implementation is common/'s (OpenSSL); the protocol names it here.
#pragma once

#include "sph/base64.hpp"

namespace sph::protocol {

using sph::base64_decode;
using sph::base64_encode;

}  // namespace sph::protocol
