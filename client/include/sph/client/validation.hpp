// Running a validation suite against a server: every case submitted, each job's stream read
// to its end (samples kept for the report), its summary fetched with job.get and checked
// against the case's expectations.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sph/client/client.hpp"
#include "sph/client/subscription.hpp"
#include "sph/client/suite.hpp"
#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_state.hpp"

namespace sph::client {

struct TimedSample {
  double t = 0.0;
  protocol::SampleEvent sample;
};

struct CaseOutcome {
  SuiteCase spec;
  std::string job_id;
  protocol::JobState state = protocol::JobState::kQueued;
  std::optional<std::string> error;  // why the job failed
  // Why the case never ran: the server refused it ("/dx: must be > 0") or could not be reached
  // or followed. Such a case has no job (or an unfinished one) and fails.
  std::optional<std::string> not_run;
  nlohmann::json summary;  // null unless the job succeeded
  std::vector<Check> checks;
  std::vector<TimedSample> samples;
  double wall_s = 0.0;  // the run's own wall time (from its summary, else its last progress)
  // The job succeeded and every expectation holds.
  bool passed() const;
  // "succeeded", "failed", ..., or "not run".
  std::string state_text() const;
};

struct SuiteOutcome {
  std::string name;
  std::vector<CaseOutcome> cases;
  double wall_s = 0.0;  // of the whole validation, as the client saw it
  bool passed() const;
  std::size_t failed_cases() const;
};

struct SuiteObserver {
  std::function<void(const SuiteCase&, const std::string& job_id)> submitted;
  std::function<void(const SuiteCase&, const protocol::JobEvent&)> event;
  std::function<void(const CaseOutcome&)> finished;
};

// Submits every case (all of them first, so that several workers can share them out), then
// follows each to its end. A case the server refuses, or that cannot be submitted or followed
// because the server cannot be reached, is recorded with `not_run` and the others still run:
// the outcome always covers every case of the suite.
SuiteOutcome run_suite(const ClientOptions& options, const Suite& suite,
                       const SuiteObserver& observer = {}, const ReconnectPolicy& policy = {});

}  // namespace sph::client
