// The method names of the protocol (README.md describes each).
#pragma once

#include <string_view>

namespace sph::protocol::method {

inline constexpr std::string_view kHello = "hello";
inline constexpr std::string_view kServerStatus = "server.status";
inline constexpr std::string_view kServerMetrics = "server.metrics";
inline constexpr std::string_view kJobSubmit = "job.submit";
inline constexpr std::string_view kJobGet = "job.get";
inline constexpr std::string_view kJobList = "job.list";
inline constexpr std::string_view kJobCancel = "job.cancel";
inline constexpr std::string_view kJobDelete = "job.delete";
inline constexpr std::string_view kJobSubscribe = "job.subscribe";
inline constexpr std::string_view kJobUnsubscribe = "job.unsubscribe";
inline constexpr std::string_view kSnapshotList = "snapshot.list";
inline constexpr std::string_view kSnapshotRead = "snapshot.read";
inline constexpr std::string_view kResultList = "result.list";
inline constexpr std::string_view kResultRead = "result.read";
// Server -> client notification.
inline constexpr std::string_view kJobEvent = "job.event";

}  // namespace sph::protocol::method
