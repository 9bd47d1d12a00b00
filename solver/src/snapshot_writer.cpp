#include "sph/snapshot_writer.hpp"

#include <fmt/format.h>

#include <fstream>

#include "hdf5_io.hpp"
#include "sph/atomic_file.hpp"

namespace sph {
namespace {

// Beside /Step#0: the datasets only the XDMF index reads.
constexpr const char* kXdmfGroup = "xdmf";

}  // namespace

std::string SnapshotWriter::file_name(int index) {
  return fmt::format("{:06d}.h5", index);
}

std::filesystem::path SnapshotWriter::write(int index, double t, std::int64_t step,
                                            const Particles& particles, const Physics& physics,
                                            const std::vector<SnapshotField>& extra) {
  std::filesystem::create_directories(dir_);
  const auto path = dir_ / file_name(index);
  const std::size_t n = particles.size();
  hdf5::write_atomically(path, [&](hid_t file) {
    // Step#0 in every file: H5Part numbers the steps of each file from 0, and ParaView's
    // H5Part reader finds nothing in a file whose only group is /Step#N for N > 0.
    hdf5::Handle group = hdf5::create_group(file, kSnapshotGroup);
    const hid_t g = group.get();
    hdf5::write_attribute(g, "Time", t);
    hdf5::write_attribute(g, "Step", step);
    hdf5::write_attribute(g, "Index", static_cast<std::int64_t>(index));
    hdf5::write_attribute(file, "time", t);
    particles.for_each_field([&](const char* name, const auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      if constexpr (std::is_same_v<T, Kind>) {
        std::vector<std::uint8_t> k(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) k[i] = static_cast<std::uint8_t>(v[i]);
        hdf5::write_dataset<std::uint8_t>(g, name, k);
      } else {
        hdf5::write_dataset<T>(g, name, v);
      }
    });
    if constexpr (kDim == 2) {
      const std::vector<double> zeros(n, 0.0);
      hdf5::write_dataset<double>(g, "z", zeros);
    }
    // The same positions and velocities as N x 3 rows (z = 0 in 2D), the XDMF geometry and
    // velocity vector, and the topology's vertex list, which every XDMF reader (ParaView's,
    // meshio) understands. In their own group: ParaView's H5Part reader fails on 2-D datasets.
    hdf5::Handle xdmf = hdf5::create_group(file, kXdmfGroup);
    std::vector<double> rows(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < kDim; ++d)
        rows[3 * i + static_cast<std::size_t>(d)] = particles.r[static_cast<std::size_t>(d)][i];
    }
    hdf5::write_rows<double>(xdmf.get(), "position", rows, 3);
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < kDim; ++d)
        rows[3 * i + static_cast<std::size_t>(d)] = particles.u[static_cast<std::size_t>(d)][i];
    }
    hdf5::write_rows<double>(xdmf.get(), "velocity", rows, 3);
    std::vector<std::int64_t> vertices(n);
    for (std::size_t i = 0; i < n; ++i) vertices[i] = static_cast<std::int64_t>(i);
    hdf5::write_rows<std::int64_t>(xdmf.get(), "vertices", vertices, 1);
    std::vector<double> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = physics.pressure(particles.rho[i]);
    hdf5::write_dataset<double>(g, "p", p);
    for (const auto& f : extra) hdf5::write_dataset<double>(g, f.name, f.values);
  });
  SnapshotRecord rec{index, t, static_cast<std::int64_t>(n), {}};
  for (const auto& f : extra) rec.extra_fields.push_back(f.name);
  std::erase_if(records_, [&](const SnapshotRecord& r) { return r.index >= index; });
  records_.push_back(std::move(rec));
  write_xdmf();
  return path;
}

double read_snapshot_time(const std::filesystem::path& path) {
  hdf5::Handle file = hdf5::open_file(path);
  if (!hdf5::has_link(file.get(), kSnapshotGroup)) {
    throw std::runtime_error(path.string() + ": has no /" + kSnapshotGroup + " group");
  }
  hdf5::Handle group = hdf5::open_group(file.get(), kSnapshotGroup);
  return hdf5::read_double_attribute(group.get(), "Time");
}

SnapshotData read_snapshot(const std::filesystem::path& path) {
  hdf5::Handle file = hdf5::open_file(path);
  if (!hdf5::has_link(file.get(), kSnapshotGroup)) {
    throw std::runtime_error(path.string() + ": has no /" + kSnapshotGroup + " group");
  }
  hdf5::Handle group = hdf5::open_group(file.get(), kSnapshotGroup);
  SnapshotData s;
  s.t = hdf5::read_double_attribute(group.get(), "Time");
  s.step = hdf5::read_int_attribute(group.get(), "Step");
  for (const auto& name : hdf5::list_links(group.get())) {
    s.fields[name] = hdf5::read_dataset<double>(group.get(), name);
  }
  return s;
}

void SnapshotWriter::write_xdmf() const {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& r : records_) {
    const std::string file = file_name(r.index);
    const auto item = [&](const std::string& name, const char* type, int precision,
                          const char* rows = "") {
      return fmt::format(
          "      <DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"{}\" "
          "Format=\"HDF\">{}:/{}/{}</DataItem>\n",
          r.particles, rows, type, precision, file, *rows ? kXdmfGroup : kSnapshotGroup, name);
    };
    x += fmt::format("   <Grid Name=\"step{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n",
                     r.index, r.t);
    x += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\">\n",
        r.particles);
    x += "  " + item("vertices", "Int", 8, " 1");
    x += "    </Topology>\n";
    x += "    <Geometry GeometryType=\"XYZ\">\n";
    x += "  " + item("position", "Float", 8, " 3");
    x += "    </Geometry>\n";
    x += "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
    x += "  " + item("velocity", "Float", 8, " 3");
    x += "    </Attribute>\n";
    const auto attribute = [&](const std::string& name, const char* type, int precision) {
      x += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n",
                       name);
      x += "  " + item(name, type, precision);
      x += "    </Attribute>\n";
    };
    for (const char* a : {"vx", "vy", "p", "rho", "m"}) attribute(a, "Float", 8);
    attribute("id", "Int", 8);
    attribute("kind", "UChar", 1);
    attribute("flags", "UChar", 1);
    attribute("level", "UChar", 1);
    for (const auto& e : r.extra_fields) attribute(e, "Float", 8);
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomically(dir_ / "snapshots.xmf", x);
}

}  // namespace sph
