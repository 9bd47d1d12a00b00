#include "sph/client/download.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>

#include "sph/sha256.hpp"

namespace sph::client {
namespace {

// One chunk of the remote file from an offset, of at most so many bytes.
using ReadChunk = std::function<protocol::SnapshotReadResult(std::int64_t, std::int64_t)>;

std::runtime_error cannot_write(const std::filesystem::path& path) {
  return std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

// Appends the remote file's bytes from `offset` to `path`, feeding them into `digest`.
void fetch_from(const ReadChunk& read, std::int64_t bytes, const std::filesystem::path& path,
                std::int64_t offset, Sha256& digest, const DownloadOptions& options,
                std::int64_t resumed_from) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | (offset > 0 ? std::ios::app : std::ios::trunc));
  if (!out) throw cannot_write(path);
  std::int64_t total = bytes;
  bool eof = offset >= total && total > 0;
  while (!eof) {
    const auto chunk =
        read(offset, std::clamp<std::int64_t>(options.chunk_bytes, 1, protocol::kMaxReadLength));
    if (chunk.offset != offset) {
      throw ProtocolError("the server answered offset " + std::to_string(chunk.offset) + " for " +
                          std::to_string(offset));
    }
    total = chunk.size;
    out.write(chunk.bytes.data(), static_cast<std::streamsize>(chunk.bytes.size()));
    out.flush();
    if (!out) throw cannot_write(path);
    digest.update(chunk.bytes);
    offset += static_cast<std::int64_t>(chunk.bytes.size());
    eof = chunk.eof;
    if (!eof && chunk.bytes.empty()) throw ProtocolError("the server returned no bytes");
    if (options.on_progress) options.on_progress({offset, total, resumed_from});
  }
}

// Downloads `bytes` bytes with digest `sha256` through `read` to `path`, continuing a prefix.
DownloadResult download(const ReadChunk& read, std::int64_t bytes, const std::string& sha256,
                        const std::string& what, const std::filesystem::path& path,
                        const DownloadOptions& options) {
  std::error_code ec;
  std::int64_t have = 0;
  if (std::filesystem::is_regular_file(path, ec)) {
    have = static_cast<std::int64_t>(std::filesystem::file_size(path, ec));
    if (ec || have > bytes) have = 0;  // not a prefix of this file: start afresh
  }
  for (std::int64_t start : {have, std::int64_t{0}}) {
    Sha256 digest;
    if (start > 0) hash_file_prefix(digest, path, static_cast<std::uintmax_t>(start));
    if (options.on_progress) options.on_progress({start, bytes, start});
    fetch_from(read, bytes, path, start, digest, options, start);
    const std::string sha = digest.hex();
    if (sha == sha256) {
      return DownloadResult{path, static_cast<std::int64_t>(std::filesystem::file_size(path)), sha,
                            start};
    }
    if (start == 0) {
      throw ChecksumError(what + ": the downloaded file's sha256 " + sha + " is not the server's " +
                          sha256);
    }
    // The bytes kept from before were not this file's: once more from the start.
  }
  throw ChecksumError("unreachable");
}

}  // namespace

DownloadResult download_snapshot(Client& client, const std::string& job_id,
                                 const protocol::SnapshotEntry& entry,
                                 const std::filesystem::path& path,
                                 const DownloadOptions& options) {
  const ReadChunk read = [&](std::int64_t offset, std::int64_t length) {
    return client.read_snapshot(protocol::SnapshotReadParams{job_id, entry.index, offset, length});
  };
  return download(read, entry.bytes, entry.sha256,
                  "snapshot " + std::to_string(entry.index) + " of " + job_id, path, options);
}

DownloadResult download_result(Client& client, const std::string& job_id,
                               const protocol::ResultFile& file, const std::filesystem::path& path,
                               const DownloadOptions& options) {
  const ReadChunk read = [&](std::int64_t offset, std::int64_t length) {
    return client.read_result_file(protocol::ResultReadParams{job_id, file.path, offset, length});
  };
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return download(read, file.bytes, file.sha256, file.path + " of " + job_id, path, options);
}

}  // namespace sph::client
