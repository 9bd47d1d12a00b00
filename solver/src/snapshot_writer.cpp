#include "sph/snapshot_writer.hpp"

#include <fmt/format.h>

#include <fstream>

#include "hdf5_io.hpp"
#include "sph/atomic_file.hpp"

namespace sph {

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
    hdf5::Handle group = hdf5::create_group(file, fmt::format("Step#{}", index));
    const hid_t g = group.get();
    hdf5::write_attribute(g, "Time", t);
    hdf5::write_attribute(g, "Step", step);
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

SnapshotData read_snapshot(const std::filesystem::path& path) {
  hdf5::Handle file = hdf5::open_file(path);
  const auto groups = hdf5::list_links(file.get());
  if (groups.size() != 1 || groups[0].rfind("Step#", 0) != 0) {
    throw std::runtime_error(path.string() + ": expected one /Step#N group");
  }
  hdf5::Handle group = hdf5::open_group(file.get(), groups[0]);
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
    const auto item = [&](const std::string& name, const char* type, int precision) {
      return fmt::format(
          "      <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
          "Format=\"HDF\">{}:/Step#{}/{}</DataItem>\n",
          r.particles, type, precision, file, r.index, name);
    };
    x += fmt::format("   <Grid Name=\"step{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n",
                     r.index, r.t);
    x += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\"/>\n",
        r.particles);
    x += "    <Geometry GeometryType=\"X_Y_Z\">\n";
    for (const char* c : {"x", "y", "z"}) x += "  " + item(c, "Float", 8);
    x += "    </Geometry>\n";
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
    for (const auto& e : r.extra_fields) attribute(e, "Float", 8);
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomically(dir_ / "snapshots.xmf", x);
}

}  // namespace sph
