#include "sph/server/event_hub.hpp"

namespace sph::server {

std::uint64_t EventHub::subscribe(std::int64_t job_id, Sink sink) {
  std::lock_guard lock(mutex_);
  const std::uint64_t handle = next_++;
  entries_.emplace(handle, Entry{job_id, std::move(sink)});
  by_job_.emplace(job_id, handle);
  return handle;
}

void EventHub::unsubscribe(std::uint64_t handle) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(handle);
  if (it == entries_.end()) return;
  auto [first, last] = by_job_.equal_range(it->second.job_id);
  for (auto j = first; j != last; ++j) {
    if (j->second == handle) {
      by_job_.erase(j);
      break;
    }
  }
  entries_.erase(it);
}

void EventHub::publish(const StoredEvent& event) {
  ++published_;
  std::lock_guard lock(mutex_);
  auto [first, last] = by_job_.equal_range(event.job_id);
  for (auto j = first; j != last; ++j) entries_.at(j->second).sink(event);
}

std::size_t EventHub::subscriptions() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace sph::server
