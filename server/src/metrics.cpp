#include "sph/server/metrics.hpp"

namespace sph::server {
namespace {

constexpr auto kRateWindow = std::chrono::seconds(10);

}  // namespace

void Metrics::sample_events(std::uint64_t published, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  samples_.emplace_back(now, published);
  while (samples_.size() > 2 && samples_[1].first <= now - kRateWindow) samples_.pop_front();
}

double Metrics::events_per_second() const {
  std::lock_guard lock(mutex_);
  if (samples_.size() < 2) return 0.0;
  const auto& [t0, n0] = samples_.front();
  const auto& [t1, n1] = samples_.back();
  const double dt = std::chrono::duration<double>(t1 - t0).count();
  return dt > 0 ? static_cast<double>(n1 - n0) / dt : 0.0;
}

}  // namespace sph::server
