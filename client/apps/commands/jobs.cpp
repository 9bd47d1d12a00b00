// sphctl submit, list, status, cancel, delete and server: one request each (submit may then
// follow its job with watch_job).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <variant>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/text_plot.hpp"
#include "sph/json_file.hpp"
#include "sph/json_paths.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/protocol/metrics_messages.hpp"

namespace sph::ctl {
namespace {

using nlohmann::json;
namespace m = protocol::method;

nlohmann::json read_case(const std::string& file, const std::vector<std::string>& sets) {
  json c;
  try {
    c = sph::read_json_file(file);
  } catch (const std::invalid_argument& e) {
    throw CliError(kExitUsage, e.what());
  }
  if (!c.is_object()) throw CliError(kExitUsage, file + ": a case is a JSON object");
  for (const auto& s : sets) {
    try {
      sph::apply_override(c, s);
    } catch (const std::invalid_argument& e) {
      throw CliError(kExitUsage, e.what());
    }
  }
  return c;
}

// "12.5": an event rate for a person.
std::string fmt_rate(double per_second) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", per_second);
  return buf;
}

std::string or_dash(const std::optional<std::string>& s) {
  return s ? *s : "-";
}

std::string progress_text(const std::optional<protocol::ProgressInfo>& p) {
  if (!p) return "-";
  return "t " + client::format_number(p->t) + " / " + client::format_number(p->end_time) +
         ", step " + std::to_string(p->step);
}

// Pads each column to its widest cell.
std::vector<std::string> align(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> w;
  for (const auto& r : rows) {
    w.resize(std::max(w.size(), r.size()));
    for (std::size_t k = 0; k < r.size(); ++k) w[k] = std::max(w[k], r[k].size());
  }
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t k = 0; k < r.size(); ++k) {
      line += r[k];
      if (k + 1 < r.size()) line += std::string(w[k] - r[k].size() + 2, ' ');
    }
    out.push_back(line);
  }
  return out;
}

// The figures of a summary worth a glance: what validation suites look at.
std::vector<std::string> summary_lines(const json& summary) {
  std::vector<std::string> lines;
  for (const char* group : {"errors", "coefficients"}) {
    const auto it = summary.find(group);
    if (it == summary.end() || !it->is_object()) continue;
    std::string line = std::string("  ") + group + ":";
    for (const auto& [k, v] : it->items()) {
      if (v.is_number()) line += " " + k + " " + client::format_number(v.get<double>());
    }
    lines.push_back(line);
  }
  std::string run = "  run:";
  for (const char* key : {"particles", "steps", "wall_s", "interactions_per_s", "threads"}) {
    const auto it = summary.find(key);
    if (it != summary.end() && it->is_number()) {
      run += std::string(" ") + key + " " + client::format_number(it->get<double>());
    }
  }
  lines.push_back(run);
  return lines;
}

std::string state_note(const protocol::JobStateResult& r) {
  if (r.deleted) return r.job_id + ": deleted";
  if (r.state == protocol::JobState::kRunning && r.cancel_requested) {
    return r.job_id + ": cancel requested; it stops at its next time step";
  }
  return r.job_id + ": " + std::string(protocol::to_string(r.state));
}

}  // namespace

Command add_submit(CLI::App& app, Context& ctx) {
  struct Options {
    std::string file;
    std::vector<std::string> sets;
    std::int64_t priority = 0;
    bool watch = false, wait = false;
    std::string key;
  };
  auto o = std::make_shared<Options>();
  auto* sub =
      app.add_subcommand("submit", "Submit a case; prints the job id ({\"job_id\"} with --json)");
  sub->add_option("case", o->file, "The case JSON file")->required();
  sub->add_option("--set", o->sets, "Override KEY=VALUE in the case (dotted keys: scheme.cfl=1)")
      ->take_all();
  sub->add_option("--priority", o->priority, "Higher runs first (-1000000..1000000)")
      ->check(CLI::Range(-protocol::kMaxPriority, protocol::kMaxPriority))
      ->capture_default_str();
  sub->add_option("--idempotency-key", o->key,
                  "Resubmitting with the same key returns the same job");
  sub->add_flag("--watch", o->watch, "Then watch the job live until it ends (exit 1 if it fails)");
  sub->add_flag("--wait", o->wait, "Then wait quietly until it ends (exit 1 if it fails)");
  return {sub, [o, &ctx] {
            protocol::SubmitParams p;
            p.case_json = read_case(o->file, o->sets);
            p.priority = o->priority;
            if (!o->key.empty()) p.idempotency_key = o->key;
            auto client = ctx.client();
            const auto r = client.submit(p);
            if (o->watch) {
              if (ctx.json()) ctx.emit({{"job_id", r.job_id}, {"created", r.created}});
              ctx.say(r.job_id);
              return watch_job(ctx, r.job_id);
            }
            if (o->wait) {
              ctx.note("submitted " + r.job_id + "; waiting for it to end");
              const int rc = watch_job(ctx, r.job_id, /*quiet=*/true);
              const auto job = client.job(r.job_id);
              if (ctx.json()) {
                ctx.emit({{"job_id", r.job_id},
                          {"created", r.created},
                          {"state", protocol::to_string(job.state)},
                          {"error", job.error ? json(*job.error) : json()}});
              } else {
                ctx.say(r.job_id);
                ctx.note(r.job_id + ": " + std::string(protocol::to_string(job.state)) +
                         (job.error ? ": " + *job.error : ""));
              }
              return rc;
            }
            if (ctx.json()) {
              ctx.emit({{"job_id", r.job_id}, {"created", r.created}});
            } else {
              ctx.say(r.job_id);
            }
            if (!r.created) ctx.note("(an earlier submission with this idempotency key)");
            return kExitOk;
          }};
}

Command add_list(CLI::App& app, Context& ctx) {
  auto state = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("list", "List the jobs, in submission order");
  sub->add_option("--state", *state, "Only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "failed", "cancelled"}));
  return {sub, [state, &ctx] {
            json params = json::object();
            if (!state->empty()) params["state"] = *state;
            const json result = ctx.client().call(m::kJobList, params);
            if (ctx.json()) {
              ctx.emit(result);
              return kExitOk;
            }
            const auto jobs = protocol::ListResult::from_json(result).jobs;
            std::vector<std::vector<std::string>> rows = {
                {"JOB", "STATE", "NAME", "PRIORITY", "PROGRESS", "CREATED"}};
            for (const auto& j : jobs) {
              rows.push_back({j.job_id, std::string(protocol::to_string(j.state)), j.name,
                              std::to_string(j.priority), progress_text(j.progress), j.created_at});
            }
            if (jobs.empty()) {
              ctx.note("no jobs");
              return kExitOk;
            }
            for (const auto& line : align(rows)) ctx.say(line);
            return kExitOk;
          }};
}

Command add_status(CLI::App& app, Context& ctx) {
  auto job_id = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("status", "Show one job (its summary once it succeeded)");
  sub->add_option("job", *job_id, "The job id")->required();
  return {sub, [job_id, &ctx] {
            const json result = ctx.client().call(m::kJobGet, {{"job_id", *job_id}});
            if (ctx.json()) {
              ctx.emit(result);
              return kExitOk;
            }
            const auto j = protocol::JobInfo::from_json(result);
            ctx.say(j.job_id + "  " + j.name + "  " + std::string(protocol::to_string(j.state)));
            if (j.error) ctx.say("  error: " + *j.error);
            ctx.say("  created " + j.created_at + ", started " + or_dash(j.started_at) +
                    ", finished " + or_dash(j.finished_at));
            std::string progress = "  progress: " + progress_text(j.progress);
            if (j.progress) {
              progress += ", wall " + client::format_duration(j.progress->wall_s);
              if (!protocol::is_final(j.state)) {
                progress += ", ETA " + client::format_duration(j.progress->eta_s);
              }
            }
            ctx.say(progress);
            ctx.say("  priority " + std::to_string(j.priority) + ", resumes " +
                    std::to_string(j.resumes) + ", events " + std::to_string(j.latest_seq) +
                    (j.checkpoint ? ", checkpoint at t " + client::format_number(j.checkpoint->t)
                                  : std::string()) +
                    (j.cancel_requested ? ", cancel requested" : ""));
            if (j.summary) {
              for (const auto& line : summary_lines(*j.summary)) ctx.say(line);
            }
            return kExitOk;
          }};
}

Command add_cancel(CLI::App& app, Context& ctx) {
  auto job_id = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("cancel", "Cancel a queued or running job");
  sub->add_option("job", *job_id, "The job id")->required();
  return {sub, [job_id, &ctx] {
            const json result = ctx.client().call(m::kJobCancel, {{"job_id", *job_id}});
            if (ctx.json()) {
              ctx.emit(result);
            } else {
              ctx.say(state_note(protocol::JobStateResult::from_json(result)));
            }
            return kExitOk;
          }};
}

Command add_delete(CLI::App& app, Context& ctx) {
  auto job_id = std::make_shared<std::string>();
  auto* sub =
      app.add_subcommand("delete", "Delete a finished job with its files (cancel it first)");
  sub->add_option("job", *job_id, "The job id")->required();
  return {sub, [job_id, &ctx] {
            const json result = ctx.client().call(m::kJobDelete, {{"job_id", *job_id}});
            if (ctx.json()) {
              ctx.emit(result);
            } else {
              ctx.say(state_note(protocol::JobStateResult::from_json(result)));
            }
            return kExitOk;
          }};
}

Command add_server(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("server", "Show the server's status (or, --metrics, its load)");
  auto metrics = std::make_shared<bool>(false);
  sub->add_flag("--metrics", *metrics,
                "Queue, attempts, connections by state, events and bytes sent (server.metrics)");
  return {sub, [&ctx, metrics] {
            auto client = ctx.client();
            if (*metrics) {
              const json result = client.call(m::kServerMetrics);
              if (ctx.json()) {
                ctx.emit(result);
                return kExitOk;
              }
              const auto s = protocol::ServerMetrics::from_json(result);
              const auto& c = s.connections;
              ctx.say("queued " + std::to_string(s.queue_length) + ", running " +
                      std::to_string(s.running_jobs) + ", attempts " +
                      std::to_string(s.attempts.total) + " (" + std::to_string(s.attempts.resumed) +
                      " resumed)");
              ctx.say("connections: " + std::to_string(c.authenticated) + " authenticated, " +
                      std::to_string(c.subscribed) + " subscribed, " +
                      std::to_string(c.unauthenticated) + " without hello; " +
                      std::to_string(c.accepted) + " accepted, " + std::to_string(c.refused) +
                      " refused, " + std::to_string(c.evicted) + " evicted, " +
                      std::to_string(c.hello_timeouts) + " hello timeouts");
              ctx.say("events: " + std::to_string(s.events.published) + " published (" +
                      fmt_rate(s.events.per_second) + "/s), " + std::to_string(s.events.sent) +
                      " sent; " + std::to_string(s.bytes_sent) + " bytes sent");
              return kExitOk;
            }
            const json result = client.call(m::kServerStatus);
            if (ctx.json()) {
              ctx.emit(result);
              return kExitOk;
            }
            const auto s = protocol::ServerStatus::from_json(result);
            std::string running;
            for (const auto& id : s.running_jobs) running += (running.empty() ? "" : ", ") + id;
            const auto& target = client.options().target;
            std::string where = client::to_string(target.endpoint());
            if (std::holds_alternative<std::filesystem::path>(target.address)) {
              where += " (" + target.describe() + ")";
            }
            ctx.say(s.server + " " + s.version + " (protocol " + std::to_string(s.protocol) +
                    ") at " + where);
            ctx.say("  up " + client::format_duration(s.uptime_s) + ", " +
                    std::to_string(s.workers) + " workers of " + std::to_string(s.threads_per_job) +
                    " threads, " + std::to_string(s.connections) + " connections");
            ctx.say("  queued " + std::to_string(s.queue_length) + ", running " +
                    (running.empty() ? "none" : running));
            return kExitOk;
          }};
}

}  // namespace sph::ctl
