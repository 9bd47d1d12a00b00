#include "sph/server/admission.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/rpc_error.hpp"

namespace sph::server {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
using protocol::RpcError;

[[noreturn]] void over(const std::string& path, const std::string& what, double estimate,
                       double limit, const std::string& text) {
  throw RpcError(ErrorCode::kOverLimit, fmt::format("{}: {}", path, text),
                 {{"path", path}, {"what", what}, {"estimate", estimate}, {"limit", limit}});
}

double perimeter(const sph::BodySpec& b) {
  switch (b.shape) {
    case sph::BodyShape::kCircle:
      return 2.0 * M_PI * b.radius;
    case sph::BodyShape::kNaca:
      return 2.1 * b.chord;
    case sph::BodyShape::kPolygon: {
      double p = 0.0;
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        p += (b.points[(i + 1) % b.points.size()] - b.points[i]).norm();
      }
      return p;
    }
  }
  return 0.0;
}

std::string mib(double bytes) {
  return fmt::format("{:.0f} MiB", bytes / (1024.0 * 1024.0));
}

}  // namespace

JobEstimate estimate_job(const sph::Case& c) {
  JobEstimate e;
  const double dx = c.dx;
  // Ghosts, periodic images and open-boundary buffers fill a layer one kernel support (plus a
  // particle) deep around the domain; bodies carry one such layer along their surface.
  const double layer = 2.0 * c.scheme.h_over_dx * dx + dx;
  const sph::Vec size = c.domain.max - c.domain.min;
  const double domain_area = size[0] * size[1];
  const double outer_area = (size[0] + 2 * layer) * (size[1] + 2 * layer);
  const double fluid_area = c.column ? c.column->width * c.column->height : domain_area;
  double area = fluid_area + (outer_area - domain_area);
  for (const auto& b : c.bodies) area += perimeter(b) * layer;
  e.particles = area / (dx * dx);
  e.memory_bytes = kBaseMemoryBytes + e.particles * kBytesPerParticle;
  e.samples = std::floor(c.end_time / c.output.every) + 2;
  e.snapshots = std::floor(c.end_time / c.output.snapshot_every) + 2;
  e.snapshot_bytes = e.snapshots * e.particles * kSnapshotBytesPerParticle;
  return e;
}

std::uint64_t machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  std::uint64_t bytes =
      pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * page : std::uint64_t{8} << 30;
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::string text;
  if (cg >> text && text != "max") {
    try {
      bytes = std::min<std::uint64_t>(bytes, std::stoull(text));
    } catch (const std::exception&) {
      // Not a number: keep the machine's.
    }
  }
  return bytes;
}

JobLimits resolve_limits(JobLimits l) {
  if (l.max_memory_bytes == 0) l.max_memory_bytes = machine_memory_bytes() / 2;
  if (l.max_particles <= 0) {
    l.max_particles =
        std::max(0.0, std::floor((static_cast<double>(l.max_memory_bytes) - kBaseMemoryBytes) /
                                 kBytesPerParticle));
  }
  return l;
}

void check_case_size(const json& case_json, const JobLimits& limits) {
  const std::size_t bytes = protocol::dump_compact(case_json).size();
  if (bytes > limits.max_case_bytes) {
    over("/", "case_bytes", static_cast<double>(bytes), static_cast<double>(limits.max_case_bytes),
         fmt::format("the case is {} bytes, over the limit of {} bytes", bytes,
                     limits.max_case_bytes));
  }
  if (!case_json.is_object() || !case_json.contains("bodies") || !case_json["bodies"].is_array()) {
    return;
  }
  const json& bodies = case_json["bodies"];
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i].is_object() || !bodies[i].contains("points")) continue;
    const std::size_t n = bodies[i]["points"].size();
    if (n > limits.max_polygon_vertices) {
      over(fmt::format("/bodies/{}/points", i), "polygon_vertices", static_cast<double>(n),
           static_cast<double>(limits.max_polygon_vertices),
           fmt::format("a polygon of {} vertices, over the limit of {}", n,
                       limits.max_polygon_vertices));
    }
  }
}

void check_estimate(const JobEstimate& e, const JobLimits& limits,
                    const std::filesystem::path& jobs_dir) {
  if (e.particles > limits.max_particles) {
    over("/dx", "particles", e.particles, limits.max_particles,
         fmt::format("about {:.3g} particles, over the limit of {:.3g} particles "
                     "(--max-particles); use a larger dx or a smaller domain",
                     e.particles, limits.max_particles));
  }
  const auto memory = static_cast<double>(limits.max_memory_bytes);
  if (e.memory_bytes > memory) {
    over("/dx", "memory", e.memory_bytes, memory,
         fmt::format("about {} of memory for {:.3g} particles, over the limit of {} "
                     "(--max-job-memory)",
                     mib(e.memory_bytes), e.particles, mib(memory)));
  }
  if (e.samples > limits.max_samples) {
    over("/output/every", "samples", e.samples, limits.max_samples,
         fmt::format("{:.3g} samples to the end time, over the limit of {:.3g}; use a larger "
                     "output interval",
                     e.samples, limits.max_samples));
  }
  struct statvfs fs {};
  if (::statvfs(jobs_dir.c_str(), &fs) == 0) {
    const double free = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
    if (e.snapshot_bytes > free) {
      over("/output/snapshot_every", "snapshot_bytes", e.snapshot_bytes, free,
           fmt::format("{:.0f} snapshots of about {} in all, more than the {} free for job "
                       "outputs; use a larger snapshot interval",
                       e.snapshots, mib(e.snapshot_bytes), mib(free)));
    }
  }
}

}  // namespace sph::server
