// result.list and result.read: every file of a job's results (case, summary, CSVs, snapshots,
// their XDMF index, plots) by its path in the job's folder, read in chunks like snapshot.read
// and verified by the client against the listed sha256.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sph/protocol/snapshot_messages.hpp"

namespace sph::protocol {

struct ResultFile {
  std::string path;  // relative to the job's folder, '/'-separated: "snapshots/000001.h5"
  std::int64_t bytes = 0;
  std::string sha256;  // lower-case hex of the whole file
  static ResultFile from_json(const nlohmann::json& j);
  bool operator==(const ResultFile&) const = default;
};
nlohmann::json to_json(const ResultFile& f);

struct ResultListResult {
  std::vector<ResultFile> files;  // by path
  static ResultListResult from_json(const nlohmann::json& j);
  bool operator==(const ResultListResult&) const = default;
};
nlohmann::json to_json(const ResultListResult& r);

struct ResultReadParams {
  std::string job_id;
  std::string path;
  std::int64_t offset = 0;
  std::int64_t length = kMaxReadLength;
  static ResultReadParams from_json(const nlohmann::json& j);
  bool operator==(const ResultReadParams&) const = default;
};
nlohmann::json to_json(const ResultReadParams& p);

// The reply of result.read is a SnapshotReadResult: {data, offset, size, eof}.

}  // namespace sph::protocol
