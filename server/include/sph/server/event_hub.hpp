// Fan-out of stored events to the sessions subscribed to a job. publish() is called after the
// event is committed, from whichever thread stored it; each sink is called on that thread,
// under the hub's lock, and must only hand the event on (a session posts it to its own thread).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>

#include "sph/server/store.hpp"

namespace sph::server {

class EventHub {
 public:
  using Sink = std::function<void(const StoredEvent&)>;

  // Returns the subscription's handle for unsubscribe().
  std::uint64_t subscribe(std::int64_t job_id, Sink sink);
  void unsubscribe(std::uint64_t handle);
  void publish(const StoredEvent& event);
  std::size_t subscriptions() const;
  // Events published since the hub was made.
  std::uint64_t published() const { return published_.load(); }

 private:
  struct Entry {
    std::int64_t job_id;
    Sink sink;
  };
  mutable std::mutex mutex_;
  std::uint64_t next_ = 1;
  std::map<std::uint64_t, Entry> entries_;
  std::multimap<std::int64_t, std::uint64_t> by_job_;
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace sph::server
