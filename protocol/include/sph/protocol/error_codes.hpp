// JSON-RPC 2.0 error codes: the standard ones (-32768..-32000 is reserved by the spec) and
// this service's application codes, which sit outside the reserved range (1001..1099).
// README.md lists when each is sent.
#pragma once

#include <string_view>

namespace sph::protocol {

enum class ErrorCode : int {
  // Standard (JSON-RPC 2.0 section 5.1).
  kParseError = -32700,      // the line is not JSON
  kInvalidRequest = -32600,  // JSON, but not a JSON-RPC 2.0 request object
  kMethodNotFound = -32601,
  kInvalidParams = -32602,  // wrong, missing or unknown params; data.path names the member
  kInternalError = -32603,  // the server failed; the request may be retried
  // Application.
  kUnauthorized = 1001,         // no successful hello yet, or a wrong token
  kJobNotFound = 1002,          // no job has ever had this id
  kQueueFull = 1003,            // the queue holds its maximum of queued jobs
  kInvalidCase = 1004,          // the case was rejected; data.path is its JSON Pointer
  kGone = 1005,                 // the job or snapshot existed but has been deleted
  kTooLarge = 1006,             // a line or JSON nesting over the server's limit
  kInvalidState = 1007,         // not possible in the job's state (delete a running job)
  kBusy = 1008,                 // the connection cap is reached, or the server is stopping
  kUnsupportedProtocol = 1009,  // hello asked for a protocol version the server lacks
  kOverLimit = 1010,            // a case over an admission limit; data.path is its JSON Pointer
};

// A stable lower-case name ("invalid_case"), for logs and for data.name.
std::string_view error_name(ErrorCode code);

constexpr int to_int(ErrorCode c) {
  return static_cast<int>(c);
}

}  // namespace sph::protocol
