#include "sph/client/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "sph/client/text_plot.hpp"

namespace sph::client {
namespace {

using nlohmann::json;
using protocol::JobState;

// Diagnostics plotted for a scene without bodies (others when an expectation names them).
const std::vector<std::string> kDiagnostics = {"max_speed", "kinetic_energy",
                                               "max_density_deviation"};

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out.empty() ? "_" : out;
}

PlotBand band_of(const Expectation& e) {
  return PlotBand{e.path + " " + e.band(), e.min, e.max};
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// The bands of the coefficient expectations for C_D ("cd" in the key) or C_L ("cl"). An
// amplitude band allows the oscillation's peaks: drawn on both sides of zero.
std::vector<PlotBand> coefficient_bands(const std::vector<Expectation>& expect,
                                        const std::string& which) {
  std::vector<PlotBand> bands;
  for (const auto& e : expect) {
    if (!starts_with(e.path, "coefficients.")) continue;
    const std::string key = e.path.substr(13);
    if (!starts_with(key, which)) continue;
    PlotBand b = band_of(e);
    const bool amplitude = key.find("amplitude") != std::string::npos;
    if (amplitude) b.label += " (and its negative)";
    bands.push_back(b);
    if (amplitude) {
      PlotBand mirror{"", std::nullopt, std::nullopt};
      if (e.max) mirror.min = -*e.max;
      if (e.min) mirror.max = -*e.min;
      bands.push_back(mirror);
    }
  }
  return bands;
}

std::vector<PlotBand> bands_for(const std::vector<Expectation>& expect, const std::string& path) {
  std::vector<PlotBand> bands;
  for (const auto& e : expect) {
    if (e.path == path) bands.push_back(band_of(e));
  }
  return bands;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    if (c == '\n') {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out;
}

std::string value_text(const Check& c) {
  return c.value ? format_number(*c.value) : "-";
}

std::string result_text(const Check& c) {
  return c.passed ? "pass" : "FAIL (" + c.note + ")";
}

struct Row {
  std::string case_name, job, state, what, value, allowed, result;
};

std::vector<Row> rows_of(const SuiteOutcome& outcome) {
  std::vector<Row> rows;
  for (const auto& c : outcome.cases) {
    const std::string state = c.state_text();
    if (c.not_run) {
      rows.push_back({c.spec.name, c.job_id.empty() ? "-" : c.job_id, state, "(the run)", "-",
                      "succeeded", "ERROR (" + *c.not_run + ")"});
    } else if (c.state != JobState::kSucceeded) {
      rows.push_back({c.spec.name, c.job_id, state, "(the run)", "-", "succeeded",
                      "FAIL (" + c.error.value_or("the job " + state) + ")"});
    }
    for (const auto& ch : c.checks) {
      rows.push_back({c.spec.name, c.job_id, state, ch.expectation.path, value_text(ch),
                      ch.expectation.band(), result_text(ch)});
    }
    if (c.checks.empty() && c.state == JobState::kSucceeded) {
      rows.push_back({c.spec.name, c.job_id, state, "(the run)", "-", "succeeded", "pass"});
    }
  }
  return rows;
}

}  // namespace

std::vector<std::string> result_table(const SuiteOutcome& outcome) {
  std::vector<Row> rows = rows_of(outcome);
  rows.insert(rows.begin(),
              Row{"CASE", "JOB", "STATE", "EXPECTATION", "VALUE", "ALLOWED", "RESULT"});
  std::array<std::size_t, 6> w{};
  for (const auto& r : rows) {
    const std::array<const std::string*, 6> cells = {&r.case_name, &r.job,   &r.state,
                                                     &r.what,      &r.value, &r.allowed};
    for (std::size_t k = 0; k < cells.size(); ++k) w[k] = std::max(w[k], cells[k]->size());
  }
  std::vector<std::string> lines;
  for (const auto& r : rows) {
    std::string line;
    const std::array<const std::string*, 6> cells = {&r.case_name, &r.job,   &r.state,
                                                     &r.what,      &r.value, &r.allowed};
    for (std::size_t k = 0; k < cells.size(); ++k) {
      line += *cells[k] + std::string(w[k] - cells[k]->size() + 2, ' ');
    }
    lines.push_back(line + r.result);
  }
  return lines;
}

std::vector<NamedFigure> figures_of(const CaseOutcome& outcome) {
  // Time series out of the samples, in the order they first appear.
  std::vector<std::string> bodies;
  std::map<std::string, PlotSeries> cd, cl, cd_p, cd_v, diagnostics, errors, probes;
  const auto add = [](PlotSeries& series, const std::string& label, double t, double v) {
    series.label = label;
    series.x.push_back(t);
    series.y.push_back(v);
  };
  for (const auto& s : outcome.samples) {
    for (const auto& b : s.sample.bodies) {
      if (!cd.contains(b.body)) bodies.push_back(b.body);
      add(cd[b.body], "C_D", s.t, b.cd);
      add(cd_p[b.body], "C_D pressure", s.t, b.cd_p);
      add(cd_v[b.body], "C_D viscous", s.t, b.cd_v);
      add(cl[b.body], "C_L", s.t, b.cl);
    }
    for (const auto& [k, v] : s.sample.diagnostics.items()) {
      if (v.is_number()) add(diagnostics[k], k, s.t, v.get<double>());
    }
    for (const auto& [k, v] : s.sample.errors) add(errors[k], k, s.t, v);
    for (const auto& [k, v] : s.sample.probes) add(probes[k], k, s.t, v);
  }
  const auto& expect = outcome.spec.expect;
  std::vector<NamedFigure> figures;
  for (const auto& body : bodies) {
    figures.push_back({slug(body) + "-cd", Figure{body + ": drag coefficient",
                                                  "t",
                                                  "C_D",
                                                  {cd[body], cd_p[body], cd_v[body]},
                                                  coefficient_bands(expect, "cd")}});
    figures.push_back({slug(body) + "-cl", Figure{body + ": lift coefficient",
                                                  "t",
                                                  "C_L",
                                                  {cl[body]},
                                                  coefficient_bands(expect, "cl")}});
  }
  for (const auto& [name, series] : diagnostics) {
    const std::string path = "diagnostics." + name;
    auto bands = bands_for(expect, path);
    const bool usual = bodies.empty() && std::find(kDiagnostics.begin(), kDiagnostics.end(),
                                                   name) != kDiagnostics.end();
    if (!usual && bands.empty()) continue;
    figures.push_back({"diagnostics-" + slug(name), Figure{path, "t", name, {series}, bands}});
  }
  for (const auto& [kind, map] : {std::pair{"errors", &errors}, std::pair{"probes", &probes}}) {
    for (const auto& [name, series] : *map) {
      const std::string path = std::string(kind) + "." + name;
      figures.push_back({std::string(kind) + "-" + slug(name),
                         Figure{path, "t", name, {series}, bands_for(expect, path)}});
    }
  }
  return figures;
}

json to_json(const SuiteOutcome& outcome) {
  json cases = json::array();
  for (const auto& c : outcome.cases) {
    json checks = json::array();
    for (const auto& ch : c.checks) {
      json band = json::object();
      if (ch.expectation.min) band["min"] = *ch.expectation.min;
      if (ch.expectation.max) band["max"] = *ch.expectation.max;
      checks.push_back({{"path", ch.expectation.path},
                        {"value", ch.value ? json(*ch.value) : json()},
                        {"expect", band},
                        {"passed", ch.passed},
                        {"note", ch.note}});
    }
    cases.push_back({{"name", c.spec.name},
                     {"case", c.spec.case_file.string()},
                     {"set", c.spec.set},
                     {"job_id", c.job_id},
                     {"state", c.state_text()},
                     {"error", c.error ? json(*c.error) : json()},
                     {"not_run", c.not_run ? json(*c.not_run) : json()},
                     {"wall_s", c.wall_s},
                     {"samples", c.samples.size()},
                     {"passed", c.passed()},
                     {"checks", checks}});
  }
  return {{"suite", outcome.name},
          {"passed", outcome.passed()},
          {"failed_cases", outcome.failed_cases()},
          {"wall_s", outcome.wall_s},
          {"cases", cases}};
}

std::filesystem::path write_report(const SuiteOutcome& outcome, const std::filesystem::path& dir,
                                   const std::string& plot_extension) {
  std::filesystem::create_directories(dir);
  std::ostringstream md;
  md << "# Validation: " << outcome.name << "\n\n";
  md << "**" << (outcome.passed() ? "PASSED" : "FAILED")
     << "**: " << outcome.cases.size() - outcome.failed_cases() << " of " << outcome.cases.size()
     << " cases passed, in " << format_duration(outcome.wall_s) << ".\n\n";
  md << "| case | job | state | expectation | value | allowed | result |\n";
  md << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows_of(outcome)) {
    md << "| " << md_escape(r.case_name) << " | " << r.job << " | " << r.state << " | `"
       << md_escape(r.what) << "` | " << r.value << " | " << md_escape(r.allowed) << " | "
       << md_escape(r.result) << " |\n";
  }
  for (const auto& c : outcome.cases) {
    md << "\n## " << c.spec.name << "\n\n";
    md << "Case `" << c.spec.case_file.string() << "`";
    if (!c.spec.set.empty()) md << " with `" << c.spec.set.dump() << "`";
    if (c.not_run) {
      md << "; **not run**: " << md_escape(*c.not_run);
    } else {
      md << "; job " << c.job_id << " " << protocol::to_string(c.state);
    }
    if (c.error) md << " (" << md_escape(*c.error) << ")";
    md << "; " << c.samples.size() << " samples; run wall time " << format_duration(c.wall_s)
       << ".\n";
    if (c.samples.empty()) continue;
    for (const auto& f : figures_of(c)) {
      const std::string file = slug(c.spec.name) + "-" + f.stem + plot_extension;
      write_plot(f.figure, dir / file);
      md << "\n![" << f.figure.title << "](" << file << ")\n";
    }
  }
  const auto report = dir / "report.md";
  std::ofstream out(report);
  out << md.str();
  std::ofstream(dir / "results.json") << to_json(outcome).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + report.string());
  return report;
}

std::string junit_xml(const SuiteOutcome& outcome) {
  std::size_t tests = 0, failures = 0, errors = 0;
  std::ostringstream cases;
  for (const auto& c : outcome.cases) {
    // The case itself (named as in the suite), then one test per expectation.
    const std::string cls = xml_escape(outcome.name + "." + c.spec.name);
    ++tests;
    cases << "    <testcase classname=\"" << xml_escape(outcome.name) << "\" name=\""
          << xml_escape(c.spec.name) << "\" time=\"" << c.wall_s << "\">\n";
    if (c.not_run) {
      // It could not be tested at all: an error, not a failure.
      ++errors;
      cases << "      <error message=\"" << xml_escape(*c.not_run) << "\">case "
            << xml_escape(c.spec.case_file.string()) << " not run</error>\n";
    } else if (c.state != JobState::kSucceeded) {
      ++failures;
      const std::string why =
          c.error.value_or("the job " + std::string(protocol::to_string(c.state)));
      cases << "      <failure message=\"" << xml_escape(why) << "\">job " << xml_escape(c.job_id)
            << " " << protocol::to_string(c.state) << "</failure>\n";
    }
    cases << "      <system-out>" << (c.job_id.empty() ? "no job" : "job " + xml_escape(c.job_id))
          << ", case " << xml_escape(c.spec.case_file.string()) << "</system-out>\n";
    cases << "    </testcase>\n";
    for (const auto& ch : c.checks) {
      ++tests;
      cases << "    <testcase classname=\"" << cls << "\" name=\""
            << xml_escape(ch.expectation.path) << "\" time=\"0\">\n";
      if (!ch.passed) {
        ++failures;
        cases << "      <failure message=\""
              << xml_escape(ch.expectation.path + ": " + ch.note + " (allowed " +
                            ch.expectation.band() + ")")
              << "\">value " << xml_escape(value_text(ch)) << ", allowed "
              << xml_escape(ch.expectation.band()) << "</failure>\n";
      }
      cases << "    </testcase>\n";
    }
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << xml_escape(outcome.name) << "\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" time=\"" << outcome.wall_s
    << "\">\n";
  x << "  <testsuite name=\"" << xml_escape(outcome.name) << "\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"0\" time=\""
    << outcome.wall_s << "\">\n";
  x << cases.str();
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

void write_junit(const SuiteOutcome& outcome, const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out << junit_xml(outcome);
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace sph::client
