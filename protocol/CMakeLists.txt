# The wire protocol shared by the server, the client and the tests: JSON-RPC 2.0 envelopes over
# NDJSON, typed messages, error codes, bounded framing. No sockets, no solver.
add_library(sph_protocol
  src/error_codes.cpp
  src/event_messages.cpp
  src/fields.cpp
  src/job_messages.cpp
  src/job_state.cpp
  src/json_parse.cpp
  src/jsonrpc.cpp
  src/line_framer.cpp
  src/metrics_messages.cpp
  src/rpc_error.cpp
  src/session_messages.cpp
  src/result_messages.cpp
  src/snapshot_messages.cpp
)
add_library(sph::protocol ALIAS sph_protocol)
target_include_directories(sph_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_protocol PUBLIC nlohmann_json::nlohmann_json sph_crypto PRIVATE sph_json_paths sph_warnings)
