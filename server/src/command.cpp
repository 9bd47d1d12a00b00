#include "sph/server/command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>

namespace sph::server {

std::string CommandResult::message() const {
  std::string m = err.find_first_not_of(" \n") != std::string::npos ? err : out;
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  if (m.size() > 500) m.resize(500);
  return m;
}

CommandResult run_command(const std::vector<std::string>& argv, double timeout_s) {
  CommandResult r;
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) {
    r.err = fmt::format("cannot create a pipe: {}", std::strerror(errno));
    return r;
  }
  if (::pipe2(err, O_CLOEXEC) != 0) {
    r.err = fmt::format("cannot create a pipe: {}", std::strerror(errno));
    ::close(out[0]);
    ::close(out[1]);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    ::execvp(cargs[0], cargs.data());
    const char msg[] = "cannot execute the program\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  if (pid < 0) {
    r.err = fmt::format("cannot start {}: {}", argv.front(), std::strerror(errno));
    ::close(out[0]);
    ::close(err[0]);
    return r;
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(timeout_s * 1e3));
  bool open_out = true, open_err = true, timed_out = false;
  while (open_out || open_err) {
    pollfd fds[2];
    nfds_t n = 0;
    if (open_out) fds[n++] = {out[0], POLLIN, 0};
    if (open_err) fds[n++] = {err[0], POLLIN, 0};
    if (::poll(fds, n, 100) > 0) {
      for (nfds_t i = 0; i < n; ++i) {
        if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        char buf[16 * 1024];
        const ssize_t got = ::read(fds[i].fd, buf, sizeof buf);
        if (got < 0 && errno == EINTR) continue;
        std::string& into = fds[i].fd == out[0] ? r.out : r.err;
        if (got <= 0) {
          (fds[i].fd == out[0] ? open_out : open_err) = false;
        } else {
          into.append(buf, static_cast<std::size_t>(got));
        }
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      timed_out = true;
      break;
    }
  }
  ::close(out[0]);
  ::close(err[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    r.err += fmt::format("\n{} did not finish within {} s", argv.front(), timeout_s);
  } else if (WIFEXITED(status)) {
    r.status = WEXITSTATUS(status);
  }
  return r;
}

}  // namespace sph::server
