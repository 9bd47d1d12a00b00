// The version sphd reports in hello and server.status.
#pragma once

#include "sph/version.hpp"

namespace sph::server {

inline constexpr const char* kServerVersion = sph::kVersion;

}  // namespace sph::server
