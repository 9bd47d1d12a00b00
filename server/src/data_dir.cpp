#include "sph/server/data_dir.hpp"

#include <fcntl.h>
#include <openssl/rand.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace sph::server {
namespace {

std::runtime_error os_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

void fsync_path(const std::filesystem::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw os_error("cannot open " + p.string());
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw os_error("cannot fsync " + p.string());
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

std::string read_token(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the token file " + file.string());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string token = trim(ss.str());
  if (token.empty()) throw std::runtime_error("the token file " + file.string() + " is empty");
  return token;
}

std::string random_token() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    throw std::runtime_error("cannot generate a random token");
  }
  std::string hex;
  for (const unsigned char b : bytes) hex += fmt::format("{:02x}", b);
  return hex;
}

}  // namespace

std::filesystem::path default_data_dir() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg != nullptr && *xdg == '/') {
    return std::filesystem::path(xdg) / "sph";
  }
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') {
    throw std::runtime_error("neither XDG_DATA_HOME nor HOME is set; pass --data DIR");
  }
  return std::filesystem::path(home) / ".local" / "share" / "sph";
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           unsigned mode) {
  // A temp name of this thread's own: the submit handler and a worker may both write a job's
  // case.json at once, and a shared "case.json.tmp" had one rename pull the file from under
  // the other's.
  auto tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw os_error("cannot create " + tmp.string());
  ::fchmod(fd, mode);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      throw os_error("cannot write " + tmp.string());
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    throw os_error("cannot fsync " + tmp.string());
  }
  ::close(fd);
  std::filesystem::rename(tmp, path);
  fsync_path(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path(),
             O_RDONLY | O_DIRECTORY);
}

DataDir::DataDir(std::filesystem::path root) : root_(std::move(root)) {
  std::filesystem::create_directories(root_);
  std::filesystem::permissions(root_, std::filesystem::perms::owner_all,
                               std::filesystem::perm_options::replace);
  std::filesystem::create_directories(jobs());
  const auto lock = root_ / "sphd.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0) throw os_error("cannot open " + lock.string());
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error("another sphd is using " + root_.string());
  }
}

DataDir::~DataDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::string DataDir::load_or_create_token(
    const std::optional<std::filesystem::path>& token_file_path) const {
  if (token_file_path) return read_token(*token_file_path);
  const auto file = token_file();
  if (!std::filesystem::exists(file)) {
    write_file_atomically(file, random_token() + "\n", 0600);
  } else {
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
      // Readable by others: tighten it rather than serve with a leaked secret unnoticed.
      ::chmod(file.c_str(), 0600);
    }
  }
  return read_token(file);
}

void DataDir::write_endpoint(std::string_view host, unsigned port) const {
  const bool v6 = host.find(':') != std::string_view::npos;
  write_file_atomically(endpoint_file(), v6 ? fmt::format("[{}]:{}\n", host, port)
                                            : fmt::format("{}:{}\n", host, port));
}

void DataDir::remove_endpoint() const {
  std::error_code ec;
  std::filesystem::remove(endpoint_file(), ec);
}

}  // namespace sph::server
