#include "sph/protocol/json_parse.hpp"

#include <algorithm>
#include <string>

#include "sph/protocol/rpc_error.hpp"

namespace sph::protocol {

std::size_t json_nesting_depth(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '[':
      case '{':
        deepest = std::max(deepest, ++depth);
        break;
      case ']':
      case '}':
        if (depth > 0) --depth;
        break;
      default:
        break;
    }
  }
  return deepest;
}

nlohmann::json parse_json(std::string_view text, std::size_t max_depth) {
  const std::size_t depth = json_nesting_depth(text);
  if (depth > max_depth) {
    throw RpcError(
        ErrorCode::kTooLarge,
        "JSON nested " + std::to_string(depth) + " deep; the limit is " + std::to_string(max_depth),
        {{"limit", max_depth}, {"what", "depth"}});
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message quotes the bytes it read, which may not be UTF-8; keep the position.
    throw RpcError(ErrorCode::kParseError, "not JSON (at byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::out_of_range&) {
    // A number literal beyond double's range (1e999): valid JSON grammar, but not a value we
    // can hold; the whole line is refused as unparseable rather than rounded to infinity.
    throw RpcError(ErrorCode::kParseError, "not JSON: a number literal overflows a double");
  }
}

}  // namespace sph::protocol
