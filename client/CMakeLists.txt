# The client of sphd: a library first (sph_client: connection, typed calls, resumable event
# streams and downloads; sph_client_tools: what sphctl draws and writes: the live view,
# validation suites, reports), then the sphctl command line. Links the protocol only, never the
# server or the solver.
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)

add_library(sph_client
  src/client.cpp
  src/connection.cpp
  src/download.cpp
  src/endpoint.cpp
  src/errors.cpp
  src/named_servers.cpp
  src/server_target.cpp
  src/subscription.cpp
  src/tcp_socket.cpp
)
add_library(sph::client ALIAS sph_client)
target_include_directories(sph_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_client
  PUBLIC sph_protocol sph_json_paths nlohmann_json::nlohmann_json
  PRIVATE sph_text sph_warnings Boost::headers OpenSSL::SSL OpenSSL::Crypto)

add_library(sph_client_tools
  src/live_view.cpp
  src/report.cpp
  src/suite.cpp
  src/text_plot.cpp
  src/validation.cpp
)
target_include_directories(sph_client_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_client_tools
  PUBLIC sph_client sph_protocol sph_text sph_plot
  PRIVATE sph_warnings)

add_executable(sphctl
  apps/sphctl.cpp
  apps/commands/context.cpp
  apps/commands/fetch.cpp
  apps/commands/jobs.cpp
  apps/commands/validate.cpp
  apps/commands/watch.cpp
)
target_include_directories(sphctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(sphctl PRIVATE sph_client sph_client_tools sph_text sph_version sph_warnings
  CLI11::CLI11)
