#include "sph/protocol/event_messages.hpp"

#include "fields.hpp"

namespace sph::protocol {

using detail::Fields;
using detail::params_fields;
using detail::result_fields;
using nlohmann::json;

namespace {

std::map<std::string, double> read_numbers(Fields& f, std::string_view key) {
  std::map<std::string, double> out;
  const auto v = f.opt_value(key);
  if (!v) return out;
  if (!v->is_object()) f.fail(key, "must be an object of numbers");
  for (const auto& [name, x] : v->items()) {
    if (!x.is_number()) {
      throw invalid_at(f.code(), f.path_of(key) + "/" + json_pointer_token(name),
                       "must be a number");
    }
    out[name] = x.get<double>();
  }
  return out;
}

SampleEvent read_sample(Fields& f) {
  SampleEvent s;
  s.step = f.integer("step");
  s.diagnostics = f.object("diagnostics");
  if (const auto bodies = f.opt_value("bodies")) {
    if (!bodies->is_array()) f.fail("bodies", "must be an array");
    for (std::size_t i = 0; i < bodies->size(); ++i) {
      auto b = result_fields((*bodies)[i], f.path_of("bodies") + "/" + std::to_string(i));
      s.bodies.push_back(BodyForces{b.string("body"), b.number("cd"), b.number("cl"),
                                    b.number("cd_p"), b.number("cd_v")});
    }
  }
  s.errors = read_numbers(f, "errors");
  s.probes = read_numbers(f, "probes");
  return s;
}

json sample_json(const SampleEvent& s) {
  json j = {{"step", s.step}, {"diagnostics", s.diagnostics}};
  if (!s.bodies.empty()) {
    json bodies = json::array();
    for (const auto& b : s.bodies) {
      bodies.push_back(
          {{"body", b.body}, {"cd", b.cd}, {"cl", b.cl}, {"cd_p", b.cd_p}, {"cd_v", b.cd_v}});
    }
    j["bodies"] = std::move(bodies);
  }
  if (!s.errors.empty()) j["errors"] = s.errors;
  if (!s.probes.empty()) j["probes"] = s.probes;
  return j;
}

}  // namespace

SubscribeParams SubscribeParams::from_json(const json& j) {
  auto f = params_fields(j);
  SubscribeParams p;
  p.job_id = f.string("job_id");
  p.after_seq = f.opt_integer("after_seq", 0).value_or(0);
  f.done();
  return p;
}

json to_json(const SubscribeParams& p) {
  return {{"job_id", p.job_id}, {"after_seq", p.after_seq}};
}

SubscribeResult SubscribeResult::from_json(const json& j) {
  auto f = result_fields(j);
  return SubscribeResult{f.integer("latest_seq")};
}

json to_json(const SubscribeResult& r) {
  return {{"latest_seq", r.latest_seq}};
}

std::string_view event_kind(const EventBody& body) {
  struct Kind {
    std::string_view operator()(const SampleEvent&) const { return "sample"; }
    std::string_view operator()(const ProgressInfo&) const { return "progress"; }
    std::string_view operator()(const SnapshotEvent&) const { return "snapshot"; }
    std::string_view operator()(const StateEvent&) const { return "state"; }
  };
  return std::visit(Kind{}, body);
}

std::string_view JobEvent::kind() const {
  return event_kind(body);
}

JobEvent JobEvent::from_json(const json& j) {
  auto f = result_fields(j);
  JobEvent e;
  e.job_id = f.string("job_id");
  e.seq = f.integer("seq", 1);
  e.t = f.number("t");
  const std::string kind = f.string("kind");
  if (kind == "sample") {
    e.body = read_sample(f);
  } else if (kind == "progress") {
    e.body = ProgressInfo::from_json(j);
  } else if (kind == "snapshot") {
    e.body = SnapshotEvent{f.integer("index", 0)};
  } else if (kind == "state") {
    const std::string name = f.string("state");
    const auto state = parse_job_state(name);
    if (!state) f.fail("state", "is not a job state");
    e.body = StateEvent{*state, f.opt_string("error")};
  } else {
    f.fail("kind", "must be one of sample, progress, snapshot, state");
  }
  return e;
}

json to_json(const JobEvent& e) {
  struct Body {
    json operator()(const SampleEvent& s) const { return sample_json(s); }
    json operator()(const ProgressInfo& p) const { return to_json(p); }
    json operator()(const SnapshotEvent& s) const { return {{"index", s.index}}; }
    json operator()(const StateEvent& s) const {
      json j = {{"state", to_string(s.state)}};
      if (s.error) j["error"] = *s.error;
      return j;
    }
  };
  json j = std::visit(Body{}, e.body);
  j["job_id"] = e.job_id;
  j["seq"] = e.seq;
  j["kind"] = e.kind();
  j["t"] = e.t;
  return j;
}

}  // namespace sph::protocol
