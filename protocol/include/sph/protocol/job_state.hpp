// The states of a job: queued -> running -> succeeded | failed | cancelled (or queued ->
// cancelled). The three final states are never left. `deleted` is never a job's state: it is
// the last event a subscriber gets when a finished job is deleted.
#pragma once

#include <optional>
#include <string_view>

namespace sph::protocol {

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled, kDeleted };

std::string_view to_string(JobState s);
// The state named `name` ("running"), or nullopt.
std::optional<JobState> parse_job_state(std::string_view name);
constexpr bool is_final(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled ||
         s == JobState::kDeleted;
}

}  // namespace sph::protocol
