// A job's results as result.list and result.read serve them: every regular file under the job's
// folder (case.json, summary.json, the CSVs, snapshots/ with snapshots.xmf, plots), by its
// '/'-separated path in that folder. Left out: checkpoint.h5 (the daemon's resume state, not a
// result) and temp files (*.tmp, still being written).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sph/protocol/result_messages.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

// The result files of the job in `dir`, by path. A snapshot's sha256 comes from its row in
// `snapshots` when the size matches (a closed snapshot never changes); every other file is
// hashed now.
std::vector<protocol::ResultFile> list_results(const std::filesystem::path& dir,
                                               const std::vector<SnapshotRow>& snapshots);

// Whether `path` names a file that list_results could list (relative, no "..", not left out).
bool is_result_path(std::string_view path);

// Up to `length` bytes of `file` from `offset`, with the file's size and whether the chunk
// reaches its end. Throws RpcError: kGone when the file is not there, kInvalidParams at
// `/offset` past its end.
protocol::SnapshotReadResult read_chunk(const std::filesystem::path& file, std::int64_t offset,
                                        std::int64_t length, const std::string& what);

}  // namespace sph::server
