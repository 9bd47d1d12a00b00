#include "sph/client/validation.hpp"

#include <algorithm>
#include <optional>
#include <variant>

#include "sph/client/errors.hpp"

namespace sph::client {

bool CaseOutcome::passed() const {
  return !not_run && state == protocol::JobState::kSucceeded &&
         std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

std::string CaseOutcome::state_text() const {
  return not_run ? "not run" : std::string(protocol::to_string(state));
}

bool SuiteOutcome::passed() const {
  return std::all_of(cases.begin(), cases.end(), [](const CaseOutcome& c) { return c.passed(); });
}

std::size_t SuiteOutcome::failed_cases() const {
  return static_cast<std::size_t>(
      std::count_if(cases.begin(), cases.end(), [](const CaseOutcome& c) { return !c.passed(); }));
}

namespace {

// Reads the job's stream to its end, then its summary, and checks the expectations.
void follow(const ClientOptions& options, std::optional<Client>& client, CaseOutcome& o,
            const SuiteObserver& observer, const ReconnectPolicy& policy) {
  Subscription events(options, o.job_id, 0, policy);
  double wall = 0.0;
  for (;;) {
    auto e = events.next(Seconds(60.0));
    if (!e) continue;
    if (observer.event) observer.event(o.spec, e->event);
    if (const auto* s = std::get_if<protocol::SampleEvent>(&e->event.body)) {
      o.samples.push_back({e->event.t, *s});
    } else if (const auto* p = std::get_if<protocol::ProgressInfo>(&e->event.body)) {
      wall = p->wall_s;
    } else if (const auto* st = std::get_if<protocol::StateEvent>(&e->event.body)) {
      if (protocol::is_final(st->state)) break;
    }
  }
  if (!client) client.emplace(options);
  const auto job = client->job(o.job_id);
  o.state = job.state;
  o.error = job.error;
  o.wall_s = wall;
  if (job.summary) {
    o.summary = *job.summary;
    if (const auto it = o.summary.find("wall_s"); it != o.summary.end() && it->is_number()) {
      o.wall_s = it->get<double>();
    }
  }
  if (o.state == protocol::JobState::kSucceeded) {
    o.checks = evaluate(o.spec.expect, o.summary);
  } else {
    for (const auto& e : o.spec.expect) {
      o.checks.push_back(
          {e, std::nullopt, false, "the job " + std::string(protocol::to_string(o.state))});
    }
  }
}

}  // namespace

SuiteOutcome run_suite(const ClientOptions& options, const Suite& suite,
                       const SuiteObserver& observer, const ReconnectPolicy& policy) {
  const auto start = Clock::now();
  SuiteOutcome out;
  out.name = suite.name;
  std::optional<Client> client;
  std::string unreachable;  // why the server cannot be reached, once it could not be
  try {
    client.emplace(options);
  } catch (const ClientError& e) {
    unreachable = e.what();
  }
  const auto not_run = [&](CaseOutcome& o, const std::string& why) {
    o.not_run = why;
    for (const auto& e : o.spec.expect) {
      o.checks.push_back({e, std::nullopt, false, "the case did not run"});
    }
    if (observer.finished) observer.finished(o);
  };
  for (const auto& c : suite.cases) {
    CaseOutcome o;
    o.spec = c;
    if (unreachable.empty()) {
      protocol::SubmitParams p;
      p.case_json = c.case_json;
      try {
        o.job_id = client->submit(p).job_id;
        if (observer.submitted) observer.submitted(c, o.job_id);
      } catch (const RemoteError& e) {
        if (e.is(protocol::ErrorCode::kUnauthorized)) {
          unreachable = e.what();
        } else {
          o.not_run = "the server refused the case: " + e.error().message;
        }
      } catch (const ClientError& e) {
        unreachable = e.what();
      }
    }
    if (o.job_id.empty() && !o.not_run) o.not_run = "cannot reach the server: " + unreachable;
    out.cases.push_back(std::move(o));
  }
  std::string lost;  // once the server is lost for good, the cases left are not followed
  for (auto& o : out.cases) {
    if (!o.not_run && !lost.empty()) o.not_run = "job " + o.job_id + " not followed: " + lost;
    if (o.not_run) {
      const std::string why = *o.not_run;
      not_run(o, why);
      continue;
    }
    try {
      follow(options, client, o, observer, policy);
    } catch (const ClientError& e) {
      lost = std::string("lost the server: ") + e.what();
      not_run(o, "job " + o.job_id + " not followed to its end: " + lost);
      continue;
    }
    if (observer.finished) observer.finished(o);
  }
  out.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace sph::client
