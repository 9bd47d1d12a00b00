// An append-only CSV time series (diagnostics.csv, probes.csv, coefficients.csv), flushed after
// every row (sync() also fsyncs); a failed write (a full disk) throws std::runtime_error. On a
// restart the rows up to the checkpoint's time are kept (written to a temp file and renamed over
// the old one, never cut in place), so the rows after it, which the resumed run writes again, are
// not duplicated.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sph {

class CsvFile {
 public:
  // Creates (or truncates) the file and writes the header, or, with resume_time, keeps the
  // existing header and the rows whose first column is <= *resume_time.
  CsvFile(std::filesystem::path path, const std::vector<std::string>& header,
          std::optional<double> resume_time = std::nullopt);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  // Numbers are written in the shortest form that reads back to the same double.
  void write_row(const std::vector<double>& values);
  // A row with a text column in second place (e.g. the body name).
  void write_row(double t, const std::string& label, const std::vector<double>& values);
  // fsync: the rows written so far survive a power cut.
  void sync();
  const std::filesystem::path& path() const { return path_; }

 private:
  void append(const std::string& line);

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

}  // namespace sph
