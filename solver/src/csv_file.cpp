#include "sph/csv_file.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sph/atomic_file.hpp"

namespace sph {

CsvFile::CsvFile(std::filesystem::path path, const std::vector<std::string>& header,
                 std::optional<double> resume_time)
    : path_(std::move(path)) {
  std::string kept;
  if (resume_time && std::filesystem::exists(path_)) {
    std::ifstream in(path_);
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {
        kept += line + "\n";
        first = false;
        continue;
      }
      const auto comma = line.find(',');
      try {
        if (std::stod(line.substr(0, comma)) <= *resume_time) kept += line + "\n";
      } catch (const std::exception&) {
        break;  // a torn last line from a crash
      }
    }
  }
  if (kept.empty()) kept = fmt::format("{}\n", fmt::join(header, ","));
  // Never cut the file in place: a crash now leaves the old rows or the kept ones, whole.
  write_file_atomically(path_, kept);
  file_ = std::fopen(path_.c_str(), "a");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
  }
}

CsvFile::~CsvFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvFile::append(const std::string& line) {
  // A full disk stops the run rather than lose rows unnoticed.
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    const int err = errno;
    std::clearerr(file_);
    throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(err));
  }
}

void CsvFile::sync() {
  if (::fsync(fileno(file_)) != 0) {
    throw std::runtime_error("cannot fsync " + path_.string() + ": " + std::strerror(errno));
  }
}

void CsvFile::write_row(const std::vector<double>& values) {
  append(fmt::format("{}\n", fmt::join(values, ",")));
}

void CsvFile::write_row(double t, const std::string& label, const std::vector<double>& values) {
  append(values.empty() ? fmt::format("{},{}\n", t, label)
                        : fmt::format("{},{},{}\n", t, label, fmt::join(values, ",")));
}

}  // namespace sph
