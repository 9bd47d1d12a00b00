#include "sph/client/client.hpp"

#include <random>

#include "sph/client/errors.hpp"
#include "sph/protocol/methods.hpp"

namespace sph::client {
namespace {

namespace m = protocol::method;
using nlohmann::json;

// Reads a result into its type; a result that does not fit is the server's fault.
template <typename T>
T read_result(std::string_view method, const json& result) {
  try {
    return T::from_json(result);
  } catch (const std::exception& e) {
    throw ProtocolError(std::string(method) + ": unexpected result: " + e.what());
  }
}

json job_id_params(const std::string& job_id) {
  return to_json(protocol::JobIdParams{job_id});
}

}  // namespace

std::string random_key() {
  std::random_device rd;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string key;
  for (int i = 0; i < 4; ++i) {
    auto v = rd();
    for (int k = 0; k < 8; ++k, v >>= 4) key += kHex[v & 15];
  }
  return key;
}

const protocol::HelloResult& Client::connect() {
  if (!connection_) {
    connection_.emplace(open_connection(options_.target, options_.timeouts));
  }
  return connection_->server();
}

json Client::call(std::string_view method, json params) {
  const bool had_connection = connection_.has_value();
  connect();
  try {
    return connection_->call(method, params);
  } catch (const TimeoutError&) {
    connection_.reset();  // a late reply must not be taken for the next request's
    throw;
  } catch (const ConnectionError&) {
    connection_.reset();
    if (!had_connection) throw;
  } catch (const ProtocolError&) {
    connection_.reset();
    throw;
  }
  // The kept connection was closed by the server meanwhile (idle, restart): once more, afresh.
  connect();
  try {
    return connection_->call(method, std::move(params));
  } catch (const ConnectionError&) {
    connection_.reset();
    throw;
  }
}

protocol::ServerStatus Client::server_status() {
  return read_result<protocol::ServerStatus>(m::kServerStatus, call(m::kServerStatus));
}

protocol::ServerMetrics Client::server_metrics() {
  return read_result<protocol::ServerMetrics>(m::kServerMetrics, call(m::kServerMetrics));
}

protocol::SubmitResult Client::submit(protocol::SubmitParams params) {
  if (!params.idempotency_key) params.idempotency_key = random_key();
  return read_result<protocol::SubmitResult>(m::kJobSubmit, call(m::kJobSubmit, to_json(params)));
}

protocol::JobInfo Client::job(const std::string& job_id) {
  return read_result<protocol::JobInfo>(m::kJobGet, call(m::kJobGet, job_id_params(job_id)));
}

std::vector<protocol::JobInfo> Client::jobs(std::optional<protocol::JobState> state) {
  return read_result<protocol::ListResult>(m::kJobList,
                                           call(m::kJobList, to_json(protocol::ListParams{state})))
      .jobs;
}

protocol::JobStateResult Client::cancel(const std::string& job_id) {
  return read_result<protocol::JobStateResult>(m::kJobCancel,
                                               call(m::kJobCancel, job_id_params(job_id)));
}

protocol::JobStateResult Client::remove(const std::string& job_id) {
  return read_result<protocol::JobStateResult>(m::kJobDelete,
                                               call(m::kJobDelete, job_id_params(job_id)));
}

std::vector<protocol::SnapshotEntry> Client::snapshots(const std::string& job_id) {
  return read_result<protocol::SnapshotListResult>(m::kSnapshotList,
                                                   call(m::kSnapshotList, job_id_params(job_id)))
      .snapshots;
}

protocol::SnapshotReadResult Client::read_snapshot(const protocol::SnapshotReadParams& params) {
  return read_result<protocol::SnapshotReadResult>(m::kSnapshotRead,
                                                   call(m::kSnapshotRead, to_json(params)));
}

std::vector<protocol::ResultFile> Client::results(const std::string& job_id) {
  return read_result<protocol::ResultListResult>(m::kResultList,
                                                 call(m::kResultList, job_id_params(job_id)))
      .files;
}

protocol::SnapshotReadResult Client::read_result_file(const protocol::ResultReadParams& params) {
  return read_result<protocol::SnapshotReadResult>(m::kResultRead,
                                                   call(m::kResultRead, to_json(params)));
}

}  // namespace sph::client
