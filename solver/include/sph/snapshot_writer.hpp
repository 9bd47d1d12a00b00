// Snapshots in the H5Part layout, one closed file per output time: `DIR/NNNNNN.h5` holding
// the group `/Step#0` (each file is a one-step H5Part file) with 1-D datasets x, y, z (zeros in
// 2D), vx, vy, p, rho, m, id, kind, flags and any module fields, the attributes Time, Step (the
// solver's step) and Index (NNNNNN); and the group `/xdmf` with what the XDMF index needs
// beyond them: the N x 3 datasets position and velocity (z = 0 in 2D) and the N x 1 vertices
// 0..N-1 (outside /Step#0, where H5Part readers expect 1-D datasets only). Beside them
// `snapshots.xmf` (XDMF 3: a Polyvertex topology, XYZ geometry, a velocity Vector and every
// scalar) lists the whole series so that ParaView (its Xdmf3 readers and the legacy one) and
// meshio open it as one time-dependent particle set.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sph/module.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"

namespace sph {

inline constexpr const char* kSnapshotGroup = "Step#0";

struct SnapshotRecord {
  int index = 0;
  double t = 0.0;
  std::int64_t particles = 0;
  std::vector<std::string> extra_fields;
  bool operator==(const SnapshotRecord&) const = default;
};

// One snapshot read back: its time, step and every 1-D dataset of its /Step#0 group.
struct SnapshotData {
  double t = 0.0;
  std::int64_t step = 0;
  std::map<std::string, std::vector<double>> fields;  // all datasets, converted to double
};
SnapshotData read_snapshot(const std::filesystem::path& path);
// The time of a snapshot, without reading its datasets.
double read_snapshot_time(const std::filesystem::path& path);

class SnapshotWriter {
 public:
  explicit SnapshotWriter(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // Writes snapshot `index` (temp file, fsync, rename) and rewrites the XDMF index.
  std::filesystem::path write(int index, double t, std::int64_t step, const Particles& particles,
                              const Physics& physics, const std::vector<SnapshotField>& extra);

  const std::vector<SnapshotRecord>& records() const { return records_; }
  // The index the next snapshot gets: the files are numbered in the order written.
  int next_index() const { return records_.empty() ? 0 : records_.back().index + 1; }
  void set_records(std::vector<SnapshotRecord> r) { records_ = std::move(r); }
  const std::filesystem::path& dir() const { return dir_; }
  static std::string file_name(int index);

 private:
  void write_xdmf() const;

  std::filesystem::path dir_;
  std::vector<SnapshotRecord> records_;
};

}  // namespace sph
