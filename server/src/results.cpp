#include "sph/server/results.hpp"

#include <algorithm>
#include <fstream>
#include <map>

#include "sph/protocol/rpc_error.hpp"
#include "sph/sha256.hpp"

namespace sph::server {

using protocol::ErrorCode;
using protocol::RpcError;

bool is_result_path(std::string_view path) {
  if (path.empty() || path.front() == '/' || path.back() == '/') return false;
  if (path.find('\0') != std::string_view::npos || path.find('\\') != std::string_view::npos)
    return false;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string_view part = path.substr(start, end - start);
    // Hidden files and folders are not results: "." and "..", and the executor's own files
    // (a Slurm job's .slurm/).
    if (part.empty() || part.front() == '.') return false;
    start = end + 1;
  }
  const std::string_view name = path.substr(path.rfind('/') + 1);
  if (name.size() >= 4 && name.substr(name.size() - 4) == ".tmp") return false;
  return path != "checkpoint.h5";
}

std::vector<protocol::ResultFile> list_results(const std::filesystem::path& dir,
                                               const std::vector<SnapshotRow>& snapshots) {
  std::map<std::string, const protocol::SnapshotEntry*> known;
  for (const auto& row : snapshots) known[row.file] = &row.entry;
  std::vector<protocol::ResultFile> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code fe;
    if (!it->is_regular_file(fe)) continue;
    const std::string rel = std::filesystem::relative(it->path(), dir, fe).generic_string();
    if (fe || !is_result_path(rel)) continue;
    const auto bytes = static_cast<std::int64_t>(it->file_size(fe));
    if (fe) continue;  // gone since it was listed
    protocol::ResultFile f{rel, bytes, {}};
    const auto k = known.find(rel);
    if (k != known.end() && k->second->bytes == bytes) {
      f.sha256 = k->second->sha256;
    } else {
      try {
        f.sha256 = sha256_file(it->path());
      } catch (const std::runtime_error&) {
        continue;  // removed (or replaced) while we looked
      }
    }
    files.push_back(std::move(f));
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.path < b.path; });
  return files;
}

protocol::SnapshotReadResult read_chunk(const std::filesystem::path& file, std::int64_t offset,
                                        std::int64_t length, const std::string& what) {
  // A plain read of a closed file (the solver writes its files to a temp file and renames it).
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (!in || ec) throw RpcError(ErrorCode::kGone, what + " is no longer there");
  const auto total = static_cast<std::int64_t>(size);
  if (offset > total) {
    throw protocol::invalid_at(ErrorCode::kInvalidParams, "/offset",
                               "is past the end of the file (" + std::to_string(total) + " bytes)");
  }
  const std::int64_t n = std::min({length, protocol::kMaxReadLength, total - offset});
  protocol::SnapshotReadResult r;
  r.offset = offset;
  r.size = total;
  r.bytes.resize(static_cast<std::size_t>(n));
  in.seekg(offset);
  in.read(r.bytes.data(), n);
  if (in.gcount() != n) throw RpcError(ErrorCode::kInternalError, "cannot read " + what);
  r.eof = offset + n >= total;
  return r;
}

}  // namespace sph::server
