// Boost.Beast for the dashboard's door (HTTP and WebSocket), on the same Asio as the TCP
// sessions (asio.hpp comes first for its Boost 1.74 work-around).
#pragma once

#include "asio.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace sph::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

}  // namespace sph::server
