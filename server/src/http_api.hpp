// The dashboard's small JSON API: routes under /api/ mapped onto the JSON-RPC methods and
// answered by the same handle_request() as the TCP sessions, so both doors give the same
// results and the same error objects (code, message, data.path). The caller has checked the
// token; everything runs on the io thread.
//   GET    /api/server                      server.status
//   GET    /api/jobs[?state=S]              job.list (each job with `particles` when known)
//   POST   /api/jobs                        job.submit  (body: its params {case, priority?, ...})
//   GET    /api/jobs/JOB_ID                 job.get
//   POST   /api/jobs/JOB_ID/cancel          job.cancel
//   DELETE /api/jobs/JOB_ID                 job.delete
//   GET    /api/jobs/JOB_ID/snapshots       snapshot.list
//   GET    /api/jobs/JOB_ID/snapshots/N     the file itself, read through snapshot.read
// Errors: the JSON-RPC error object as {"error": {...}} with an HTTP status that fits its code.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "sph/server/handlers.hpp"

namespace sph::server {

struct ApiReply {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::string filename;  // set for a download
};

class HttpApi {
 public:
  explicit HttpApi(Service& service) : service_(service) {}
  ApiReply handle(std::string_view verb, std::string_view target, const std::string& body);

 private:
  ApiReply call(const std::string& method, nlohmann::json params);
  ApiReply download(const std::string& job_id, std::int64_t index);
  void add_particles(nlohmann::json& jobs);

  Service& service_;
  // The fluid particle count of each job at its first sample, once known.
  std::map<std::int64_t, std::int64_t> particles_;
};

}  // namespace sph::server
