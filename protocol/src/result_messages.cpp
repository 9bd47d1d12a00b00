#include "sph/protocol/result_messages.hpp"

#include "fields.hpp"

namespace sph::protocol {

using detail::params_fields;
using detail::result_fields;
using nlohmann::json;

ResultFile ResultFile::from_json(const json& j) {
  auto f = result_fields(j);
  return ResultFile{f.string("path"), f.integer("bytes", 0), f.string("sha256")};
}

json to_json(const ResultFile& f) {
  return {{"path", f.path}, {"bytes", f.bytes}, {"sha256", f.sha256}};
}

ResultListResult ResultListResult::from_json(const json& j) {
  auto f = result_fields(j);
  ResultListResult r;
  for (const auto& e : f.array("files")) r.files.push_back(ResultFile::from_json(e));
  return r;
}

json to_json(const ResultListResult& r) {
  json list = json::array();
  for (const auto& e : r.files) list.push_back(to_json(e));
  return {{"files", std::move(list)}};
}

ResultReadParams ResultReadParams::from_json(const json& j) {
  auto f = params_fields(j);
  ResultReadParams p;
  p.job_id = f.string("job_id");
  p.path = f.string("path");
  if (p.path.empty()) f.fail("path", "must not be empty");
  p.offset = f.opt_integer("offset", 0).value_or(0);
  p.length = f.opt_integer("length", 1).value_or(kMaxReadLength);
  f.done();
  return p;
}

json to_json(const ResultReadParams& p) {
  return {{"job_id", p.job_id}, {"path", p.path}, {"offset", p.offset}, {"length", p.length}};
}

}  // namespace sph::protocol
