// Snapshot downloads: chunk after chunk of snapshot.read appended to the output file (flushed
// each time, so an interrupted download leaves a valid prefix), resumed from the end of such a
// prefix, and the whole file checked against the sha256 that snapshot.list gives.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "sph/client/client.hpp"
#include "sph/client/errors.hpp"
#include "sph/protocol/result_messages.hpp"
#include "sph/protocol/snapshot_messages.hpp"

namespace sph::client {

// The downloaded file does not match the server's sha256.
class ChecksumError : public ClientError {
 public:
  using ClientError::ClientError;
};

struct DownloadProgress {
  std::int64_t done = 0;   // bytes in the file so far
  std::int64_t total = 0;  // of the whole snapshot
  std::int64_t resumed_from = 0;
};

struct DownloadOptions {
  std::int64_t chunk_bytes = protocol::kMaxReadLength;
  // After each chunk is written; it may throw to abandon the download (the prefix stays).
  std::function<void(const DownloadProgress&)> on_progress;
};

struct DownloadResult {
  std::filesystem::path path;
  std::int64_t bytes = 0;
  std::string sha256;
  std::int64_t resumed_from = 0;  // bytes already there and kept; 0 for a fresh download
};

// Downloads snapshot `entry` of `job_id` to `path`. A file already at `path` that is no longer
// than the snapshot is taken for an interrupted download and continued from its end (a complete
// one is only checked). When a continued file fails the check it is fetched again from the
// start, once; ChecksumError when that fails too. std::runtime_error when `path` cannot be
// written; ClientError from the calls.
DownloadResult download_snapshot(Client& client, const std::string& job_id,
                                 const protocol::SnapshotEntry& entry,
                                 const std::filesystem::path& path,
                                 const DownloadOptions& options = {});

// The same for any result file (result.list, result.read); creates the folders above `path`.
DownloadResult download_result(Client& client, const std::string& job_id,
                               const protocol::ResultFile& file, const std::filesystem::path& path,
                               const DownloadOptions& options = {});

}  // namespace sph::client
