// Typed messages: every one round-trips through JSON, and bad params are rejected with the
// JSON Pointer of the offending member.
#include <gtest/gtest.h>

#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/protocol/metrics_messages.hpp"
#include "sph/protocol/rpc_error.hpp"
#include "sph/protocol/session_messages.hpp"
#include "sph/protocol/snapshot_messages.hpp"

namespace sph::protocol {
namespace {

using nlohmann::json;

template <class T>
void expect_round_trip(const T& value) {
  const json j = to_json(value);
  EXPECT_EQ(T::from_json(json::parse(j.dump())), value) << j.dump();
}

RpcError params_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const RpcError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return RpcError(ErrorCode::kInternalError, "none");
}

TEST(Messages, RoundTrip) {
  expect_round_trip(HelloParams{"secret", 1});
  expect_round_trip(HelloResult{"sphd", "0.1.0", 1});
  expect_round_trip(ServerStatus{"sphd", "0.1.0", 1, 12.5, 2, 4, 3, {"job-1", "job-4"}, 7});
  expect_round_trip(SubmitParams{{{"dx", 0.05}}, 5, "key-1"});
  expect_round_trip(SubmitParams{{{"dx", 0.05}}, 0, std::nullopt});
  expect_round_trip(SubmitResult{"job-3", false});
  expect_round_trip(JobIdParams{"job-3"});
  expect_round_trip(ProgressInfo{0.5, 2.0, 100, 0.001, 3.5, 10.5});
  JobInfo info;
  info.job_id = "job-9";
  info.name = "taylor_green";
  info.state = JobState::kSucceeded;
  info.priority = -2;
  info.idempotency_key = "k";
  info.created_at = "2025-01-01T00:00:00.000Z";
  info.started_at = "2025-01-01T00:00:01.000Z";
  info.finished_at = "2025-01-01T00:00:09.500Z";
  info.progress = ProgressInfo{2.0, 2.0, 400, 0.001, 8.5, 0.0};
  info.summary = json{{"steps", 400}};
  info.latest_seq = 77;
  info.resumes = 1;
  info.checkpoint = CheckpointMark{1.5, 300};
  expect_round_trip(info);
  JobInfo queued;
  queued.job_id = "job-10";
  queued.created_at = "2025-01-01T00:00:00.000Z";
  expect_round_trip(queued);
  expect_round_trip(ListParams{JobState::kRunning});
  expect_round_trip(ListParams{});
  expect_round_trip(ListResult{{info, queued}});
  expect_round_trip(JobStateResult{"job-1", JobState::kRunning, true, false});
  expect_round_trip(SubscribeParams{"job-1", 12});
  expect_round_trip(SubscribeResult{40});
  expect_round_trip(SnapshotEntry{3, 1.5, 38904, std::string(64, 'a')});
  expect_round_trip(SnapshotListResult{{{0, 0.0, 10, "ab"}, {1, 0.5, 12, "cd"}}});
  expect_round_trip(SnapshotReadParams{"job-1", 2, 65536, 1024});
  expect_round_trip(SnapshotReadResult{std::string("\0\x01\xff bytes", 9), 64, 100, false});
}

TEST(Messages, EventsOfEveryKindRoundTrip) {
  SampleEvent s;
  s.step = 12;
  s.diagnostics = {{"kinetic_energy", 0.125}, {"particles", 400}};
  s.bodies = {{"cylinder", 1.5, -0.02, 1.1, 0.4}};
  s.errors = {{"velocity_l2", 0.01}};
  s.probes = {{"p1", 3.0}};
  expect_round_trip(JobEvent{"job-1", 5, 0.25, s});
  expect_round_trip(JobEvent{"job-1", 6, 0.3, ProgressInfo{0.3, 2.0, 14, 0.01, 1.0, 5.0}});
  expect_round_trip(JobEvent{"job-1", 7, 0.5, SnapshotEvent{1}});
  expect_round_trip(JobEvent{"job-1", 8, 2.0, StateEvent{JobState::kFailed, "blow-up at t = 2"}});

  const json wire = to_json(JobEvent{"job-1", 9, 0.75, SnapshotEvent{2}});
  EXPECT_EQ(
      wire,
      (json{{"job_id", "job-1"}, {"seq", 9}, {"kind", "snapshot"}, {"t", 0.75}, {"index", 2}}));
  EXPECT_EQ(to_json(JobEvent{"job-1", 10, 0.0, StateEvent{JobState::kRunning, {}}})["state"],
            "running");
}

TEST(Messages, ParamsErrorsNameTheMember) {
  const auto missing = params_error([] { SubscribeParams::from_json(json::object()); });
  EXPECT_EQ(missing.code(), ErrorCode::kInvalidParams);
  EXPECT_EQ(missing.data()["path"], "/job_id");

  const auto negative = params_error([] {
    SubscribeParams::from_json({{"job_id", "job-1"}, {"after_seq", -1}});
  });
  EXPECT_EQ(negative.data()["path"], "/after_seq");
  EXPECT_NE(std::string(negative.what()).find("/after_seq: must be an integer >= 0"),
            std::string::npos)
      << negative.what();

  const auto fractional = params_error([] {
    SnapshotReadParams::from_json({{"job_id", "j"}, {"index", 1.5}});
  });
  EXPECT_EQ(fractional.data()["path"], "/index");

  const auto unknown = params_error([] {
    JobIdParams::from_json({{"job_id", "job-1"}, {"jobid", 2}});
  });
  EXPECT_EQ(unknown.data()["path"], "/jobid");

  const auto not_object = params_error([] { SubmitParams::from_json({{"case", "cases/x.json"}}); });
  EXPECT_EQ(not_object.data()["path"], "/case");

  const auto priority = params_error([] {
    SubmitParams::from_json({{"case", json::object()}, {"priority", kMaxPriority + 1}});
  });
  EXPECT_EQ(priority.data()["path"], "/priority");

  const auto state = params_error([] { ListParams::from_json({{"state", "sleeping"}}); });
  EXPECT_EQ(state.data()["path"], "/state");

  const auto escaped = params_error([] {
    JobIdParams::from_json({{"job_id", "j"}, {"a/b~c", 1}});
  });
  EXPECT_EQ(escaped.data()["path"], "/a~1b~0c");

  const auto huge = params_error([] {
    SubscribeParams::from_json({{"job_id", "j"}, {"after_seq", 18446744073709551615ull}});
  });
  EXPECT_EQ(huge.data()["path"], "/after_seq");
}

TEST(Messages, ResultsIgnoreMembersANewerServerAdds) {
  json r = to_json(HelloResult{"sphd", "9.9", 1});
  r["features"] = {"more"};
  EXPECT_EQ(HelloResult::from_json(r), (HelloResult{"sphd", "9.9", 1}));
}

TEST(Messages, ServerMetricsRoundTripAndStateDeletedIsFinal) {
  ServerMetrics m;
  m.uptime_s = 3.5;
  m.queue_length = 2;
  m.running_jobs = 1;
  m.attempts = {4, 1};
  m.connections = {15, 2, 1, 300, 3, 285, 7};
  m.events = {154, 153, 49.9};
  m.bytes_sent = 85036;
  expect_round_trip(m);
  EXPECT_EQ(to_json(m)["connections"]["evicted"], 285);
  EXPECT_EQ(parse_job_state("deleted"), JobState::kDeleted);
  EXPECT_TRUE(is_final(JobState::kDeleted));
  const auto e = JobEvent::from_json(
      json{{"job_id", "job-1"}, {"seq", 9}, {"kind", "state"}, {"t", 0.3}, {"state", "deleted"}});
  EXPECT_EQ(std::get<StateEvent>(e.body).state, JobState::kDeleted);
}

}  // namespace
}  // namespace sph::protocol
