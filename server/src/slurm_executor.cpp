#include "sph/server/slurm_executor.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sph/case.hpp"
#include "sph/server/admission.hpp"
#include "sph/server/command.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/job_id.hpp"
#include "sph/server/worker_lines.hpp"
#include "sph/server/worker_protocol.hpp"

namespace sph::server {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The executor's own files, in a hidden folder of the job's (hidden files are no results).
constexpr char kFolder[] = ".slurm";
constexpr char kEventLog[] = ".slurm/events.ndjson";
constexpr char kWorkerLog[] = ".slurm/worker.log";
constexpr char kScript[] = ".slurm/job.sh";
constexpr char kRecord[] = ".slurm/slurm.json";
// The batch script's own marks in the event log, around each attempt's worker lines.
constexpr std::string_view kAttemptMark = "slurm.attempt";  // {"job", "restarts", "node"}
constexpr std::string_view kExitMark = "slurm.exit";        // {"job", "status"}
constexpr int kLastLineWaitS = 10;

// Single quotes for bash.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

// slurm.json: the batch job followed, where its lines begin, how far they are recorded.
struct FollowRecord {
  std::string slurm_job;
  std::int64_t start = 0;
  std::int64_t recorded_to = 0;
  json requeues = json::array();
};

std::optional<FollowRecord> read_record(const std::filesystem::path& dir) {
  std::ifstream in(dir / kRecord);
  if (!in) return std::nullopt;
  try {
    const json j = json::parse(in);
    FollowRecord r;
    r.slurm_job = j.at("slurm_job").get<std::string>();
    r.start = j.value("start", std::int64_t{0});
    r.recorded_to = j.value("recorded_to", std::int64_t{0});
    r.requeues = j.value("requeues", json::array());
    return r;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

void write_record(const std::filesystem::path& dir, const FollowRecord& r) {
  write_file_atomically(dir / kRecord, json{{"slurm_job", r.slurm_job},
                                            {"start", r.start},
                                            {"recorded_to", r.recorded_to},
                                            {"requeues", r.requeues}}
                                               .dump(2) +
                                           "\n");
}

std::int64_t file_size_or_zero(const std::filesystem::path& p) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(p, ec);
  return ec ? 0 : static_cast<std::int64_t>(n);
}

std::string tail_of(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> kept;
  for (std::string l; std::getline(in, l);) {
    kept.push_back(l.substr(0, 500));
    if (kept.size() > lines) kept.erase(kept.begin());
  }
  std::string s;
  for (const auto& l : kept) s += "\n" + l;
  return s;
}

bool final_state(const std::string& s) {
  return s != "PENDING" && s != "RUNNING" && s != "COMPLETING" && s != "CONFIGURING" &&
         s != "REQUEUED" && s != "REQUEUE_HOLD" && s != "REQUEUE_FED" && s != "RESIZING" &&
         s != "SUSPENDED" && s != "STOPPED" && s != "SIGNALING" && s != "STAGE_OUT" &&
         s != "RESV_DEL_HOLD" && s != "SPECIAL_EXIT";
}

// The job's follower: reads the event log from a byte offset, in whole lines.
class LogFollower {
 public:
  LogFollower(std::filesystem::path file, std::int64_t start)
      : file_(std::move(file)), pos_(start) {}
  // Calls on_line(text, end_offset) for each whole line appended since the last call.
  template <typename F>
  void poll(F&& on_line) {
    if (fd_ < 0) {
      fd_ = ::open(file_.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd_ < 0) return;
      ::lseek(fd_, static_cast<off_t>(pos_), SEEK_SET);
    }
    while (reader_.read(
        fd_,
        [&](std::string_view line) {
          pos_ += static_cast<std::int64_t>(line.size()) + 1;
          on_line(line, pos_);
        },
        false)) {
    }
  }
  LogFollower(const LogFollower&) = delete;
  LogFollower& operator=(const LogFollower&) = delete;
  ~LogFollower() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  std::filesystem::path file_;
  std::int64_t pos_;
  int fd_ = -1;
  LineReader reader_;
};

}  // namespace

std::vector<SlurmJob> parse_squeue(const std::string& out) {
  std::vector<SlurmJob> jobs;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (int i = 0; i < 4; ++i) {
      const auto bar = line.find('|', start);
      if (bar == std::string::npos) break;
      f.push_back(line.substr(start, bar - start));
      start = bar + 1;
    }
    if (f.size() != 4) continue;
    f.push_back(line.substr(start));
    jobs.push_back({f[0], f[1], f[2], f[3], f[4], ""});
  }
  return jobs;
}

std::optional<SlurmJob> parse_scontrol(const std::string& out) {
  SlurmJob j;
  std::istringstream in(out);
  for (std::string word; in >> word;) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = word.substr(0, eq), value = word.substr(eq + 1);
    if (key == "JobId") j.id = value;
    if (key == "JobName") j.name = value;
    if (key == "JobState") j.state = value;
    if (key == "Reason") j.reason = value;
    if (key == "ExitCode") j.exit_code = value;
    if (key == "WorkDir") j.work_dir = value;
  }
  if (j.id.empty()) return std::nullopt;
  return j;
}

SlurmExecutor::SlurmExecutor(SlurmExecutorOptions options, spdlog::logger& log)
    : options_(std::move(options)), log_(log) {}

std::optional<std::vector<SlurmJob>> SlurmExecutor::queue(Clock::time_point not_before) {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  if (queue_ && polled_ > not_before &&
      std::chrono::duration<double>(now - polled_).count() < options_.poll_interval_s) {
    return queue_;
  }
  const auto r =
      run_command({"squeue", "-h", "-u", std::to_string(::getuid()), "-o", "%i|%T|%r|%j|%Z"});
  polled_ = now;
  if (!r.ok()) {
    log_.warn("squeue failed: {}", r.message());
    queue_.reset();
    return std::nullopt;
  }
  queue_ = parse_squeue(r.out);
  return queue_;
}

std::optional<SlurmJob> SlurmExecutor::finished_job(const std::string& id) {
  const auto s = run_command({"scontrol", "show", "job", "-o", id});
  if (s.ok()) {
    if (auto j = parse_scontrol(s.out)) return j;
  }
  // Records that scontrol forgot (MinJobAge) are in accounting, where there is one.
  const auto a = run_command({"sacct", "-n", "-P", "-X", "-j", id, "-o", "JobID,State,ExitCode"});
  if (a.ok()) {
    std::istringstream in(a.out);
    for (std::string line; std::getline(in, line);) {
      const auto b1 = line.find('|'), b2 = line.rfind('|');
      if (b1 == std::string::npos || b1 == b2 || line.substr(0, b1) != id) continue;
      SlurmJob j;
      j.id = id;
      const std::string state = line.substr(b1 + 1, b2 - b1 - 1);  // "CANCELLED by 0"
      j.state = state.substr(0, state.find(' '));
      j.reason = state.find(' ') == std::string::npos ? "None" : state.substr(state.find(' ') + 1);
      j.exit_code = line.substr(b2 + 1);
      return j;
    }
  }
  return std::nullopt;
}

std::string SlurmExecutor::submit(const JobRecord& job, const std::filesystem::path& dir,
                                  bool resume) {
  const std::string name = format_job_id(job.id);
  const auto d = std::filesystem::absolute(dir);
  const std::string script = fmt::format(
      "#!/bin/bash\n"
      "# {name} of sphd, as a Slurm batch job (written by sphd --executor slurm). sph-worker's\n"
      "# stdout goes to {log}, which sphd follows; its log goes to {wlog}.\n"
      "cd {dir} || exit 1\n"
      "restarts=${{SLURM_RESTART_COUNT:-0}}\n"
      "printf '\\n{{\"jsonrpc\":\"2.0\",\"method\":\"{attempt}\",\"params\":{{\"job\":\"%s\","
      "\"restarts\":%d,\"node\":\"%s\"}}}}\\n' \"$SLURM_JOB_ID\" \"$restarts\" \"$(hostname)\" "
      ">>{log}\n"
      "resume={resume}\n"
      "if [ \"$restarts\" -gt 0 ]; then resume=--resume; fi\n"
      "export MALLOC_ARENA_MAX=2\n"
      "{worker} --dir {dir} --threads {cpus} --checkpoint-interval {every} $resume "
      ">>{log} 2>>{wlog} &\n"
      "pid=$!\n"
      "# Slurm's SIGTERM (scancel, time limit, preemption) reaches the worker, which checkpoints.\n"
      "trap 'kill -TERM $pid 2>/dev/null' TERM\n"
      "while :; do wait $pid; status=$?; kill -0 $pid 2>/dev/null || break; done\n"
      "printf '{{\"jsonrpc\":\"2.0\",\"method\":\"{exit}\",\"params\":{{\"job\":\"%s\","
      "\"status\":%d}}}}\\n' \"$SLURM_JOB_ID\" \"$status\" >>{log}\n"
      "exit $status\n",
      fmt::arg("name", name), fmt::arg("log", kEventLog), fmt::arg("wlog", kWorkerLog),
      fmt::arg("dir", quote(d.string())), fmt::arg("attempt", kAttemptMark),
      fmt::arg("exit", kExitMark), fmt::arg("resume", resume ? "--resume" : "''"),
      fmt::arg("worker", quote(std::filesystem::absolute(options_.worker).string())),
      fmt::arg("cpus", std::max(1, options_.cpus)),
      fmt::arg("every", options_.checkpoint_interval_s));
  std::filesystem::create_directories(d / kFolder);
  write_file_atomically(d / kScript, script, 0755);

  // Memory: the admission estimate of the case's peak, in MiB.
  double memory = kBaseMemoryBytes;
  try {
    memory = estimate_job(sph::Case::from_json(job.case_json)).memory_bytes;
  } catch (const std::exception&) {
    // A case that cannot be read fails in the worker, with its reason.
  }
  std::vector<std::string> args = {
      "sbatch",
      "--parsable",
      "--job-name=" + name,
      "--chdir=" + d.string(),
      "--output=" + (d / kFolder / "slurm-%j.out").string(),
      "--open-mode=append",
      "--requeue",
      "--nodes=1",
      "--ntasks=1",
      fmt::format("--cpus-per-task={}", std::max(1, options_.cpus)),
      fmt::format("--mem={}M", static_cast<std::int64_t>(std::ceil(memory / (1024.0 * 1024.0))))};
  if (options_.time_limit_s > 0) {
    args.push_back(
        fmt::format("--time={}", static_cast<std::int64_t>(std::ceil(options_.time_limit_s / 60))));
  }
  if (!options_.partition.empty()) args.push_back("--partition=" + options_.partition);
  if (!options_.account.empty()) args.push_back("--account=" + options_.account);
  args.insert(args.end(), options_.extra.begin(), options_.extra.end());
  args.push_back((d / kScript).string());
  const auto r = run_command(args, 120.0);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (!r.ok() || id.empty() || id.find_first_not_of("0123456789_") != std::string::npos) {
    throw std::runtime_error("sbatch refused the job: " + r.message());
  }
  log_.info("{}: submitted to Slurm as batch job {} ({})", name, id,
            fmt::join(args.begin() + 2, args.end() - 1, " "));
  return id;
}

void SlurmExecutor::abandon(const JobRecord& job, const std::filesystem::path& dir) {
  const auto rec = read_record(dir);
  if (!rec) return;
  {
    std::lock_guard lock(mutex_);
    if (!ended_.insert(rec->slurm_job).second) return;
  }
  const auto r = run_command({"scancel", rec->slurm_job});
  if (r.ok()) {
    log_.info("{}: scancel {} (cancelled before sphd re-attached)", format_job_id(job.id),
              rec->slurm_job);
  } else {
    log_.warn("{}: scancel {} failed: {}", format_job_id(job.id), rec->slurm_job, r.message());
  }
}

Attempt SlurmExecutor::run(const JobRecord& job, const std::filesystem::path& dir, bool resume,
                           ExecutionEvents& events, sph::RunControl& control) {
  const std::string name = format_job_id(job.id);
  const auto log_file = dir / kEventLog;
  Attempt a;
  a.t = job.progress ? job.progress->t : 0.0;

  // The batch job to follow: the one recorded, unless this daemon saw it end; else one that
  // sbatch started for this folder before slurm.json was written; else a new one.
  FollowRecord rec;
  std::error_code ec;
  std::filesystem::create_directories(dir / kFolder, ec);
  const auto recorded = read_record(dir);
  bool attached = false;
  Clock::time_point submitted{};
  {
    std::lock_guard lock(mutex_);
    attached = recorded && !ended_.contains(recorded->slurm_job);
  }
  if (attached) {
    rec = *recorded;
    log_.info("{}: re-attached to Slurm batch job {}", name, rec.slurm_job);
  } else {
    try {
      // Without squeue nobody can tell whether a batch job runs already: wait for it.
      auto q = queue();
      for (bool logged = false; !q; logged = true) {
        if (!logged) log_.warn("{}: waiting for squeue before submitting", name);
        if (control.cancel.load() || control.suspend.load()) {
          a.end = control.cancel.load() ? Attempt::End::kCancelled : Attempt::End::kSuspended;
          return a;
        }
        std::this_thread::sleep_for(std::chrono::seconds(2));
        q = queue();
      }
      std::vector<SlurmJob> mine;
      {
        const auto d = std::filesystem::absolute(dir).string();
        std::lock_guard lock(mutex_);
        for (const auto& j : *q) {
          if (j.name == name && j.work_dir == d && !ended_.contains(j.id)) mine.push_back(j);
        }
      }
      if (!mine.empty()) {
        // Its lines follow those recorded from the batch job before it, if any.
        if (recorded) rec.start = rec.recorded_to = recorded->recorded_to;
        rec.slurm_job = mine.front().id;
        for (std::size_t i = 1; i < mine.size(); ++i) {
          log_.warn("{}: cancelling Slurm batch job {}, a second copy", name, mine[i].id);
          run_command({"scancel", mine[i].id});
        }
        log_.info("{}: adopted Slurm batch job {}", name, rec.slurm_job);
      } else {
        rec.start = file_size_or_zero(log_file);
        rec.recorded_to = rec.start;
        rec.slurm_job = submit(job, dir, resume);
        submitted = Clock::now();
      }
      write_record(dir, rec);
    } catch (const std::exception& e) {
      a.end = Attempt::End::kCrashed;
      a.error = e.what();
      return a;
    }
  }

  WorkerLines lines(name, events, log_, a.t);
  LogFollower follower(log_file, rec.start);
  std::optional<int> exit_status;
  std::string last_state;
  bool was_running = false;
  std::string requeue_reason = "reason not seen by sphd";
  bool cancel_sent = false;
  auto saved = Clock::now();
  std::int64_t recorded_to = rec.recorded_to;
  const auto save = [&](bool now) {
    if (!now && recorded_to == rec.recorded_to) return;
    if (!now && Clock::now() - saved < std::chrono::seconds(1)) return;
    rec.recorded_to = recorded_to;
    try {
      write_record(dir, rec);
    } catch (const std::exception& e) {
      log_.warn("{}: cannot write {}: {}", name, kRecord, e.what());
    }
    saved = Clock::now();
  };
  const auto drain = [&] {
    follower.poll([&](std::string_view text, std::int64_t end) {
      const bool record = end > rec.recorded_to;
      const int starts = lines.starts;
      const auto n = lines.line(text, record);
      if (record && !lines.store_error) recorded_to = end;
      // A start counts a resume: never record it twice.
      if (lines.starts != starts) save(true);
      if (!n) return;
      if (n->method == kAttemptMark) {
        lines.new_attempt();
        exit_status.reset();
        const auto restarts = n->params.value("restarts", 0);
        if (restarts > 0 && record) {
          const auto node = n->params.value("node", std::string());
          log_.warn(
              "{}: Slurm requeued batch job {} ({}); restart {} on {} resumes from its "
              "checkpoint",
              name, rec.slurm_job, requeue_reason, restarts, node);
          rec.requeues.push_back(
              {{"restart", restarts}, {"t", lines.t}, {"node", node}, {"reason", requeue_reason}});
          save(true);
        }
      } else if (n->method == kExitMark) {
        exit_status = n->params.value("status", -1);
      }
    });
  };
  const auto ended = [&] {
    std::lock_guard lock(mutex_);
    ended_.insert(rec.slurm_job);
  };

  for (;;) {
    drain();
    save(false);
    if (lines.store_error && !cancel_sent) {
      run_command({"scancel", rec.slurm_job});
      cancel_sent = true;
    }
    if (control.cancel.load() && !cancel_sent) {
      const auto r = run_command({"scancel", rec.slurm_job});
      if (!r.ok()) log_.warn("{}: scancel {} failed: {}", name, rec.slurm_job, r.message());
      cancel_sent = r.ok();
    }
    if (control.suspend.load() && !lines.store_error && !control.cancel.load()) {
      save(true);
      a.t = lines.t;
      a.end = Attempt::End::kSuspended;
      log_.info("{}: left running as Slurm batch job {}; sphd re-attaches at its next start", name,
                rec.slurm_job);
      return a;
    }
    const auto q = queue(submitted);
    if (!q) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s));
      continue;
    }
    const auto it = std::find_if(q->begin(), q->end(),
                                 [&](const SlurmJob& j) { return j.id == rec.slurm_job; });
    if (it != q->end() && !final_state(it->state)) {
      if (it->state != last_state) {
        log_.info("{}: Slurm batch job {} {} (reason: {})", name, rec.slurm_job, it->state,
                  it->reason);
        if (it->state == "RUNNING") {
          was_running = true;
        } else if (was_running && it->state != "COMPLETING") {
          // Back in the queue after it ran: requeued (its next attempt's mark records it).
          requeue_reason = fmt::format("seen {}, reason {}", it->state, it->reason);
          was_running = false;
        }
        last_state = it->state;
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s / 2));
      continue;
    }
    // Not listed (or listed as ended): scontrol has the last word on whether it still runs.
    if (const auto j = finished_job(rec.slurm_job); j && !final_state(j->state)) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s / 2));
      continue;
    }
    break;
  }

  // The batch job has left the queue: the rest of its lines, then its end.
  drain();
  ended();
  const auto info = finished_job(rec.slurm_job);
  const std::string state = info ? info->state : "UNKNOWN";
  // A shared file system may show the last lines a little after the batch job ends (NFS caches
  // file sizes for seconds): a batch job that completed gets that long to show its last line.
  for (int i = 0; i < kLastLineWaitS && state == "COMPLETED" && !lines.reported_end(); ++i) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    drain();
  }
  save(true);
  const std::string reason = info && info->reason != "None" ? ", reason " + info->reason : "";
  const std::string slurm = fmt::format("Slurm batch job {} ended {}{}", rec.slurm_job, state,
                                        reason + (info ? ", exit code " + info->exit_code : ""));
  log_.info("{}: {}", name, slurm);
  const auto reported = lines.reported_end();
  a.t = lines.t;
  a.progress = lines.progress;
  if (lines.store_error) {
    a.end = Attempt::End::kFailed;
    a.error = "cannot record its results: " + *lines.store_error;
  } else if (cancel_sent) {
    a.end = Attempt::End::kCancelled;
  } else if (reported && (reported->end == Attempt::End::kSucceeded ||
                          reported->end == Attempt::End::kFailed)) {
    a = *reported;
  } else if (state == "CANCELLED") {
    a.end = Attempt::End::kCancelled;
    a.error = "cancelled in Slurm (scancel, or an administrator): " + slurm;
  } else if (state == "TIMEOUT" || state == "DEADLINE") {
    a.end = Attempt::End::kFailed;
    a.error = "time limit: " + slurm;
  } else if (state == "OUT_OF_MEMORY" || (exit_status && *exit_status == worker::kExitMemory)) {
    a.end = Attempt::End::kFailed;
    a.error = "memory limit: " + slurm + tail_of(dir / kWorkerLog, 6);
  } else if (exit_status && *exit_status == worker::kExitUsage) {
    a.end = Attempt::End::kFailed;
    a.error = "the worker refused the job:" + tail_of(dir / kWorkerLog, 6);
  } else {
    // Preempted, node failure, killed, or gone without a word: another attempt resumes it.
    a.end = Attempt::End::kCrashed;
    a.error = slurm + (exit_status ? fmt::format(", worker status {}", *exit_status) : "") +
              tail_of(dir / kWorkerLog, 6);
  }
  return a;
}

}  // namespace sph::server
