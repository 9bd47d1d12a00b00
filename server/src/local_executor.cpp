#include "sph/server/local_executor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/server/job_id.hpp"
#include "sph/server/worker_lines.hpp"
#include "sph/server/worker_protocol.hpp"

extern char** environ;

namespace sph::server {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kStderrLines = 12;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

struct Pipe {
  Fd read, write;
};

Pipe make_pipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  return Pipe{Fd(fds[0]), Fd(fds[1])};
}

std::string describe_status(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return fmt::format("was killed by signal {} ({})", sig, ::strsignal(sig));
  }
  return fmt::format("exited with status {}", WEXITSTATUS(status));
}

std::string mib(std::uint64_t bytes) {
  return fmt::format("{} MiB", bytes >> 20);
}

}  // namespace

std::filesystem::path default_worker_path() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "sph-worker";
  return self.parent_path() / "sph-worker";
}

LocalExecutor::LocalExecutor(LocalExecutorOptions options, spdlog::logger& log)
    : options_(std::move(options)), log_(log) {}

Attempt LocalExecutor::run(const JobRecord& job, const std::filesystem::path& dir, bool resume,
                           ExecutionEvents& events, sph::RunControl& control) {
  const std::string name = format_job_id(job.id);
  Attempt a;
  a.t = job.progress ? job.progress->t : 0.0;

  // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> args = {options_.worker.string(),
                                   "--dir",
                                   dir.string(),
                                   "--threads",
                                   std::to_string(std::max(1, options_.threads)),
                                   "--checkpoint-interval",
                                   fmt::format("{}", options_.checkpoint_interval_s)};
  if (resume) args.emplace_back("--resume");
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "MALLOC_ARENA_MAX=", 17) != 0) env.emplace_back(*e);
  }
  // Each thread's malloc arena reserves 64 MiB of address space: keep them few under RLIMIT_AS.
  env.emplace_back("MALLOC_ARENA_MAX=2");
  std::vector<char*> argv, envp;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);

  Pipe out, err;
  try {
    out = make_pipe();
    err = make_pipe();
  } catch (const std::exception& e) {
    a.end = Attempt::End::kCrashed;
    a.error = e.what();
    return a;
  }
  const pid_t parent = ::getpid();
  const rlim_t limit = options_.memory_limit_bytes;
  const pid_t pid = ::fork();
  if (pid < 0) {
    a.end = Attempt::End::kCrashed;
    a.error = std::string("cannot start a worker: ") + std::strerror(errno);
    return a;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(out.write.get(), STDOUT_FILENO);
    ::dup2(err.write.get(), STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    if (limit > 0) {
      const rlimit r{limit, limit};
      ::setrlimit(RLIMIT_AS, &r);
    }
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "sph-worker: cannot execute the worker\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: whichever runs first
  out.write.reset();
  err.write.reset();
  log_.debug("{}: worker {} started ({})", name, pid, fmt::join(args, " "));

  const auto send = [pid](int sig) {
    ::kill(-pid, sig);
    ::kill(pid, sig);
  };
  const auto started = Clock::now();
  std::optional<Clock::time_point> term_sent;
  bool killed = false, cancelled = false, timed_out = false;
  WorkerLines lines(name, events, log_, a.t);
  const auto on_stdout = [&](std::string_view line) { lines.line(line); };
  std::deque<std::string> tail;

  const auto on_stderr = [&](std::string_view line) {
    log_.debug("{} worker: {}", name, line);
    tail.emplace_back(line.substr(0, 500));
    if (tail.size() > kStderrLines) tail.pop_front();
  };

  // Stops the child when asked to, or when it passes a limit; called every 100 ms.
  const auto enforce = [&] {
    if (killed) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    if (lines.store_error) {
      send(SIGKILL);
      killed = true;
    } else if (control.cancel.load()) {
      send(SIGKILL);
      killed = cancelled = true;
    } else if (options_.time_limit_s > 0 && elapsed > options_.time_limit_s) {
      send(SIGKILL);
      killed = timed_out = true;
    } else if (control.suspend.load() && !term_sent) {
      send(SIGTERM);
      term_sent = Clock::now();
    } else if (term_sent && std::chrono::duration<double>(Clock::now() - *term_sent).count() >
                                options_.suspend_grace_s) {
      log_.warn("{}: its worker did not stop within {} s of SIGTERM; killing it", name,
                options_.suspend_grace_s);
      send(SIGKILL);
      killed = true;
    }
  };

  LineReader out_lines, err_lines;
  bool out_open = true, err_open = true;
  while (out_open || err_open) {
    pollfd fds[2];
    nfds_t n = 0;
    if (out_open) fds[n++] = {out.read.get(), POLLIN, 0};
    if (err_open) fds[n++] = {err.read.get(), POLLIN, 0};
    const int ready = ::poll(fds, n, 100);
    if (ready > 0) {
      for (nfds_t i = 0; i < n; ++i) {
        if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        if (fds[i].fd == out.read.get()) {
          out_open = out_lines.read(fds[i].fd, on_stdout);
        } else {
          err_open = err_lines.read(fds[i].fd, on_stderr);
        }
      }
    }
    enforce();
  }
  // Its pipes are closed; it may still run (a worker that closed them itself): keep enforcing.
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) break;
    enforce();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::string last_lines;
  for (const auto& l : tail) last_lines += "\n" + l;
  const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == worker::kExitOk;
  const bool out_of_memory = (WIFEXITED(status) && WEXITSTATUS(status) == worker::kExitMemory) ||
                             last_lines.find("bad_alloc") != std::string::npos;

  a.t = lines.t;
  a.progress = lines.progress;
  const auto& finished = lines.finished;
  const auto& failed = lines.failed;
  if (lines.store_error) {
    a.end = Attempt::End::kFailed;
    a.error = "cannot record its results: " + *lines.store_error;
  } else if (cancelled) {
    a.end = Attempt::End::kCancelled;
  } else if (timed_out) {
    a.end = Attempt::End::kFailed;
    a.error =
        fmt::format("time limit: ran {} s of wall time (--max-job-seconds)", options_.time_limit_s);
  } else if (finished && exited_ok) {
    a = *lines.reported_end();
  } else if (term_sent) {
    a.end = Attempt::End::kSuspended;  // stopped while stopping: resumes from its checkpoint
  } else if (failed) {
    a = *lines.reported_end();
  } else if (out_of_memory) {
    a.end = Attempt::End::kFailed;
    a.error = fmt::format(
        "memory limit: the run needed more than {} of address space "
        "(--max-job-memory){}",
        mib(options_.memory_limit_bytes), last_lines);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == worker::kExitUsage) {
    a.end = Attempt::End::kFailed;
    a.error = "the worker refused the job:" + last_lines;
  } else {
    a.end = Attempt::End::kCrashed;
    a.error = fmt::format("its worker (pid {}) {}{}", pid, describe_status(status),
                          last_lines.empty() ? "" : "; last lines of its stderr:" + last_lines);
  }
  return a;
}

}  // namespace sph::server
