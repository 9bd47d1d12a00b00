// The dashboard's files (server/web/), compiled into sphd by server/web/embed.cmake: nothing is
// read from disk or fetched from the network at run time.
#pragma once

#include <string_view>

namespace sph::server {

struct WebAsset {
  std::string_view path;  // "/app.js"
  std::string_view content_type;
  std::string_view body;
};

// The asset at `path`, or nullptr.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace sph::server
