#include "http_api.hpp"

#include <charconv>
#include <cstdio>
#include <optional>
#include <vector>

#include "sph/protocol/base64.hpp"
#include "sph/protocol/error_codes.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/server/job_id.hpp"

namespace sph::server {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
namespace m = protocol::method;

unsigned http_status(int code) {
  switch (static_cast<ErrorCode>(code)) {
    case ErrorCode::kParseError:
    case ErrorCode::kInvalidRequest:
    case ErrorCode::kInvalidParams:
    case ErrorCode::kInvalidCase:
    case ErrorCode::kTooLarge:
      return 400;
    case ErrorCode::kUnauthorized:
      return 401;
    case ErrorCode::kJobNotFound:
    case ErrorCode::kMethodNotFound:
      return 404;
    case ErrorCode::kInvalidState:
      return 409;
    case ErrorCode::kGone:
      return 410;
    case ErrorCode::kQueueFull:
    case ErrorCode::kBusy:
      return 503;
    default:
      return 500;
  }
}

ApiReply error_reply(unsigned status, ErrorCode code, const std::string& message) {
  return {
      status,
      "application/json",
      protocol::dump_compact(
          {{"error", {{"code", protocol::to_int(code)}, {"message", message}, {"data", nullptr}}}}),
      {}};
}

std::vector<std::string_view> split(std::string_view path) {
  std::vector<std::string_view> parts;
  while (!path.empty()) {
    const auto slash = path.find('/');
    const auto part = path.substr(0, slash);
    if (!part.empty()) parts.push_back(part);
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return parts;
}

// The value of `key` in a query string ("state=running&x=1"), without %-decoding (the values
// this API takes are plain words).
std::optional<std::string> query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto part = query.substr(0, amp);
    const auto eq = part.find('=');
    if (eq != std::string_view::npos && part.substr(0, eq) == key)
      return std::string(part.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

}  // namespace

ApiReply HttpApi::call(const std::string& method, json params) {
  protocol::Request request;
  request.id = 1;
  request.method = method;
  request.params = std::move(params);
  SessionState state;
  state.authenticated = true;  // the caller checked the token
  Handled h = handle_request(service_, state, request);
  // job.submit defers its validation (Handled::deferred). The API answers in the same call, so
  // it runs it here: on the network thread, which a very large case then holds up (the JSON-RPC
  // doors, TCP and WebSocket, offload it).
  if (!h.reply && h.deferred) h.reply = h.deferred();
  if (!h.reply) return {500, "application/json", R"({"error":{"message":"no reply"}})", {}};
  const protocol::Response& r = *h.reply;
  if (r.error) {
    return {
        http_status(r.error->code),
        "application/json",
        protocol::dump_compact(
            {{"error",
              {{"code", r.error->code}, {"message", r.error->message}, {"data", r.error->data}}}}),
        {}};
  }
  return {200, "application/json", protocol::dump_compact(*r.result), {}};
}

void HttpApi::add_particles(json& jobs) {
  for (auto& job : jobs) {
    const auto id = parse_job_id(job.value("job_id", std::string()));
    if (!id) continue;
    auto it = particles_.find(*id);
    if (it == particles_.end() && job.value("latest_seq", std::int64_t{0}) > 1) {
      // The first sample comes within the job's first few events.
      for (const auto& e : service_.store.events_after(*id, 0, 8)) {
        const json ev = json::parse(*e.line, nullptr, false);
        const auto& p = ev.is_object() ? ev["params"] : ev;
        if (p.is_object() && p.value("kind", "") == "sample" && p.contains("diagnostics") &&
            p["diagnostics"].contains("particles")) {
          it = particles_.emplace(*id, p["diagnostics"]["particles"].get<std::int64_t>()).first;
          break;
        }
      }
    }
    job["particles"] = it == particles_.end() ? json(nullptr) : json(it->second);
  }
}

ApiReply HttpApi::download(const std::string& job_id, std::int64_t index) {
  std::string bytes;
  for (;;) {
    ApiReply chunk =
        call(std::string(m::kSnapshotRead), {{"job_id", job_id},
                                             {"index", index},
                                             {"offset", static_cast<std::int64_t>(bytes.size())}});
    if (chunk.status != 200) return chunk;
    const json r = json::parse(chunk.body);
    bytes += protocol::base64_decode(r.at("data").get<std::string>());
    if (r.at("eof").get<bool>()) break;
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.h5", static_cast<long long>(index));
  return {200, "application/x-hdf5", std::move(bytes), job_id + "-" + name};
}

ApiReply HttpApi::handle(std::string_view verb, std::string_view target, const std::string& body) {
  const auto q = target.find('?');
  const std::string_view query = q == std::string_view::npos ? "" : target.substr(q + 1);
  const auto parts = split(target.substr(0, q));
  const auto n = parts.size();
  // parts[0] is "api".
  const bool get = verb == "GET", post = verb == "POST";
  if (n == 2 && parts[1] == "server" && get)
    return call(std::string(m::kServerStatus), json::object());
  if (n == 2 && parts[1] == "jobs" && get) {
    json params = json::object();
    if (const auto state = query_value(query, "state")) params["state"] = *state;
    ApiReply r = call(std::string(m::kJobList), params);
    if (r.status == 200) {
      json list = json::parse(r.body);
      add_particles(list["jobs"]);
      r.body = protocol::dump_compact(list);
    }
    return r;
  }
  if (n == 2 && parts[1] == "jobs" && post) {
    json params = json::parse(body, nullptr, false);
    if (params.is_discarded()) {
      return error_reply(400, ErrorCode::kParseError, "the request body is not JSON");
    }
    if (!params.is_object()) {
      return error_reply(400, ErrorCode::kInvalidParams,
                         "the request body is job.submit's params: {\"case\": {...}, ...}");
    }
    return call(std::string(m::kJobSubmit), std::move(params));
  }
  if (n >= 3 && parts[1] == "jobs") {
    const std::string job_id(parts[2]);
    if (n == 3 && get) return call(std::string(m::kJobGet), {{"job_id", job_id}});
    if (n == 3 && verb == "DELETE") return call(std::string(m::kJobDelete), {{"job_id", job_id}});
    if (n == 4 && parts[3] == "cancel" && post)
      return call(std::string(m::kJobCancel), {{"job_id", job_id}});
    if (n == 4 && parts[3] == "snapshots" && get)
      return call(std::string(m::kSnapshotList), {{"job_id", job_id}});
    if (n == 5 && parts[3] == "snapshots" && get) {
      std::int64_t index = -1;
      const auto s = parts[4];
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), index);
      if (ec != std::errc() || p != s.data() + s.size() || index < 0) {
        return error_reply(404, ErrorCode::kInvalidParams, "no snapshot " + std::string(s));
      }
      return download(job_id, index);
    }
  }
  return error_reply(
      404, ErrorCode::kMethodNotFound,
      std::string(verb) + " " + std::string(target.substr(0, q)) + " is not part of the API");
}

}  // namespace sph::server
