#include "sph/protocol/error_codes.hpp"

namespace sph::protocol {

std::string_view error_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::kParseError:
      return "parse_error";
    case ErrorCode::kInvalidRequest:
      return "invalid_request";
    case ErrorCode::kMethodNotFound:
      return "method_not_found";
    case ErrorCode::kInvalidParams:
      return "invalid_params";
    case ErrorCode::kInternalError:
      return "internal_error";
    case ErrorCode::kUnauthorized:
      return "unauthorized";
    case ErrorCode::kJobNotFound:
      return "job_not_found";
    case ErrorCode::kQueueFull:
      return "queue_full";
    case ErrorCode::kInvalidCase:
      return "invalid_case";
    case ErrorCode::kGone:
      return "gone";
    case ErrorCode::kTooLarge:
      return "too_large";
    case ErrorCode::kInvalidState:
      return "invalid_state";
    case ErrorCode::kBusy:
      return "busy";
    case ErrorCode::kUnsupportedProtocol:
      return "unsupported_protocol";
    case ErrorCode::kOverLimit:
      return "over_limit";
  }
  return "unknown";
}

}  // namespace sph::protocol
