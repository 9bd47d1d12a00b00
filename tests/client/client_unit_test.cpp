// The client's pure parts, without sockets: server addresses and where they come from, dotted
// JSON paths, the terminal drawing, the live view of a job, suites and their expectations, and
// what a validation writes (table, figures with their bands, report, JUnit XML).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "processes.hpp"
#include "sph/client/endpoint.hpp"
#include "sph/client/errors.hpp"
#include "sph/client/live_view.hpp"
#include "sph/client/report.hpp"
#include "sph/client/server_target.hpp"
#include "sph/client/suite.hpp"
#include "sph/client/text_plot.hpp"
#include "sph/json_paths.hpp"
#include "sph/sha256.hpp"

namespace sph::client {
namespace {

using nlohmann::json;
using protocol::JobState;

TEST(Endpoint, ParsesTheFormsSphdWrites) {
  EXPECT_EQ(parse_endpoint("127.0.0.1:7878"), (Endpoint{"127.0.0.1", 7878}));
  EXPECT_EQ(parse_endpoint("localhost:1\n"), (Endpoint{"localhost", 1}));
  EXPECT_EQ(parse_endpoint(":9000"), (Endpoint{"127.0.0.1", 9000}));
  EXPECT_EQ(parse_endpoint("[::1]:80"), (Endpoint{"::1", 80}));
  EXPECT_EQ(to_string(Endpoint{"::1", 80}), "[::1]:80");
  for (const char* bad : {"", "host", "host:", "host:0", "host:65536", "host:12x", "::1:80"}) {
    EXPECT_THROW(parse_endpoint(bad), std::invalid_argument) << bad;
  }
}

TEST(ServerTarget, FlagsBeatTheEnvironmentWhichBeatsTheLocalDaemonsFiles) {
  test::TempDir dir;
  const auto data = dir.path() / "xdg" / "sph";
  std::filesystem::create_directories(data);
  std::ofstream(data / "token") << "local-token\n";
  std::ofstream(data / "endpoint") << "127.0.0.1:4242\n";
  Environment env;
  env.xdg_data_home = (dir.path() / "xdg").string();
  env.home = "/nonexistent";

  auto local = resolve_target(std::nullopt, std::nullopt, env);
  EXPECT_EQ(local.token, "local-token");
  EXPECT_EQ(local.endpoint(), (Endpoint{"127.0.0.1", 4242}));
  std::ofstream(data / "endpoint") << "127.0.0.1:4343\n";
  EXPECT_EQ(local.endpoint().port, 4343) << "the endpoint file is read at every connection";

  env.sph_server = "10.0.0.1:1";
  env.sph_token = "env-token";
  auto from_env = resolve_target(std::nullopt, std::nullopt, env);
  EXPECT_EQ(from_env.endpoint(), (Endpoint{"10.0.0.1", 1}));
  EXPECT_EQ(from_env.token, "env-token");

  auto from_flags = resolve_target("10.0.0.2:2", "flag-token", env);
  EXPECT_EQ(from_flags.endpoint(), (Endpoint{"10.0.0.2", 2}));
  EXPECT_EQ(from_flags.token, "flag-token");

  EXPECT_THROW(resolve_target("nonsense", "t", env), std::invalid_argument);
  Environment empty;
  empty.home = dir.path().string();
  EXPECT_THROW(resolve_target(std::nullopt, std::nullopt, empty), ConnectionError)
      << "no token anywhere";
  const auto no_daemon = resolve_target(std::nullopt, "t", empty);
  EXPECT_EQ(std::get<std::filesystem::path>(no_daemon.address),
            dir.path() / ".local" / "share" / "sph" / "endpoint");
  EXPECT_THROW(no_daemon.endpoint(), ConnectionError) << "no endpoint file: no local daemon";
}

TEST(ServerTarget, NamedServersByContextThenTheEnvironmentThenTheirDefault) {
  test::TempDir dir;
  const auto conf = dir.path() / "config" / "sph";
  std::filesystem::create_directories(conf);
  std::ofstream(dir.path() / "lab.token") << "lab-token\n";
  std::ofstream(conf / "servers.json") << json{
      {"default", "lab"},
      {"servers",
       {{"lab", {{"server", "10.0.0.5:7878"}, {"token_file", (dir.path() / "lab.token").string()}}},
        {"laptop", {{"server", "127.0.0.1:7000"}, {"token", "laptop-token"}}}}}};
  Environment env;
  env.home = "/nonexistent";
  env.xdg_config_home = (dir.path() / "config").string();

  auto by_default = resolve_target(std::nullopt, std::nullopt, env);
  EXPECT_EQ(by_default.endpoint(), (Endpoint{"10.0.0.5", 7878}));
  EXPECT_EQ(by_default.token, "lab-token") << "read from its token_file";
  auto named = resolve_target(std::nullopt, std::nullopt, env, "laptop");
  EXPECT_EQ(named.endpoint(), (Endpoint{"127.0.0.1", 7000}));
  EXPECT_EQ(named.token, "laptop-token");
  env.sph_context = "laptop";
  EXPECT_EQ(resolve_target(std::nullopt, std::nullopt, env).endpoint().port, 7000);
  env.sph_context.reset();
  env.sph_server = "10.0.0.1:1";
  env.sph_token = "env-token";
  EXPECT_EQ(resolve_target(std::nullopt, std::nullopt, env).token, "env-token")
      << "SPH_SERVER beats the default";
  EXPECT_EQ(resolve_target(std::nullopt, std::nullopt, env, "lab").token, "lab-token")
      << "a name asked for beats SPH_SERVER";
  EXPECT_EQ(resolve_target("10.0.0.2:2", "flag", env, "lab").endpoint().port, 2)
      << "--server beats everything";
  try {
    resolve_target(std::nullopt, std::nullopt, env, "labb");
    FAIL() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "no server named \"labb\" (did you mean \"lab\"?)");
  }
  std::ofstream(conf / "servers.json") << R"({"servers": {"x": {"sever": "h:1", "token": "t"}}})";
  try {
    resolve_target(std::nullopt, std::nullopt, env, "x");
    FAIL() << "a misspelt member was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/servers/x/sever: unknown member (did you mean "
                                         "\"server\"?)"),
              std::string::npos)
        << e.what();
  }
}

TEST(JsonPaths, SetsAndFindsDottedPaths) {
  json doc = {{"dx", 0.02}, {"domain", {{"max", {1.0, 1.0}}}}};
  apply_override(doc, "dx=0.05");
  apply_override(doc, "domain.max.1=2");
  apply_override(doc, "scheme.tic=false");
  apply_override(doc, "name=my run");
  EXPECT_EQ(doc["dx"], 0.05);
  EXPECT_EQ(doc["domain"]["max"], json({1.0, 2}));
  EXPECT_EQ(doc["scheme"]["tic"], false);
  EXPECT_EQ(doc["name"], "my run");
  for (const char* bad : {"dx", "=1", "domain.max.5=1", "dx.a=1", "a..b=1"}) {
    EXPECT_THROW(apply_override(doc, bad), std::invalid_argument) << bad;
  }
  ASSERT_NE(find_path(doc, "domain.max.1"), nullptr);
  EXPECT_EQ(*find_path(doc, "domain.max.1"), 2);
  EXPECT_EQ(find_path(doc, "domain.min"), nullptr);
  EXPECT_EQ(find_path(doc, "dx.x"), nullptr);
}

TEST(TextPlot, BarsAndPlotsScaleToTheirRange) {
  EXPECT_EQ(progress_bar(0.5, 12), "[#####-----]");
  EXPECT_EQ(progress_bar(2.0, 6), "[####]");
  EXPECT_EQ(progress_bar(-1.0, 6), "[----]");
  EXPECT_EQ(sparkline({0, 1, 2, 3, 4, 5, 6, 7}, 8), "▁▂▃▄▅▆▇█");
  EXPECT_EQ(sparkline({0, 1, 2, 3, 4, 5, 6, 7}, 3), "▁▅█") << "the most recent, scaled to them";
  EXPECT_EQ(sparkline({5, 5}, 8), "▁▁") << "a flat series sits at the bottom";
  const auto rows = text_plot({0.0, 1.0}, 10, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], " █");
  EXPECT_EQ(rows[1], "▁█");
  EXPECT_EQ(format_duration(3.21), "3.2 s");
  EXPECT_EQ(format_duration(65), "1 min 05 s");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(format_bytes(38904), "38.9 kB");
}

protocol::JobEvent event(std::int64_t seq, double t, protocol::EventBody body) {
  return protocol::JobEvent{"job-7", seq, t, std::move(body)};
}

protocol::SampleEvent cylinder_sample(std::int64_t step, double cd, double cl) {
  protocol::SampleEvent s;
  s.step = step;
  s.diagnostics = {{"max_speed", 1.2}};
  s.bodies = {{"cylinder", cd, cl, 0.8 * cd, 0.2 * cd}};
  return s;
}

TEST(LiveView, ShowsProgressAndTheCoefficientsOfEachBody) {
  LiveView view("job-7");
  view.set_name("cylinder_re100");
  view.add(event(1, 0.0, protocol::StateEvent{JobState::kQueued, std::nullopt}));
  view.add(event(2, 0.0, protocol::StateEvent{JobState::kRunning, std::nullopt}));
  for (int k = 0; k < 20; ++k) {
    view.add(event(3 + k, 0.25 * k, cylinder_sample(10 * k, 1.3 + 0.01 * k, 0.3 * std::sin(k))));
  }
  view.add(event(23, 5.0, protocol::ProgressInfo{5.0, 10.0, 200, 0.01, 12.0, 12.0}));
  const auto lines = view.render(100);
  ASSERT_GE(lines.size(), 6u);
  EXPECT_NE(lines[0].find("job-7  cylinder_re100  running"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("50%"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("step 200"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("ETA 12 s"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("cylinder  C_D 1.49"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("C_L"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("█"), std::string::npos) << "a plot of C_D's history: " << lines[3];
  EXPECT_FALSE(view.finished());
  view.add(event(24, 10.0, protocol::StateEvent{JobState::kFailed, "blow-up at t = 9"}));
  EXPECT_TRUE(view.finished());
  EXPECT_EQ(view.error(), "blow-up at t = 9");
  EXPECT_NE(view.render(100)[0].find("failed: blow-up"), std::string::npos);
}

TEST(LiveView, ShowsDiagnosticsAndErrorsWithoutBodies) {
  LiveView view("job-1");
  protocol::SampleEvent s;
  s.diagnostics = {{"max_speed", 0.9}, {"kinetic_energy", 0.2}, {"particles", 418}};
  s.errors = {{"decay", 0.01}};
  view.add(event(1, 0.1, s));
  const auto lines = view.render(100);
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  EXPECT_NE(all.find("max_speed 0.9"), std::string::npos) << all;
  EXPECT_NE(all.find("kinetic_energy 0.2"), std::string::npos) << all;
  EXPECT_NE(all.find("decay 0.01"), std::string::npos) << all;
  EXPECT_EQ(all.find("C_D"), std::string::npos) << all;
  EXPECT_NE(view.log_line(event(1, 0.1, s))->find("max_speed 0.9"), std::string::npos);
  EXPECT_FALSE(view.log_line(event(2, 0.1, protocol::ProgressInfo{})).has_value());
}

json write(const std::filesystem::path& file, const json& j) {
  std::ofstream(file) << j.dump();
  return j;
}

TEST(ValidationSuite, ReadsCasesRelativeToItsFolderAndAppliesTheirOverrides) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "suites");
  write(dir.path() / "tg.json",
        {{"name", "taylor_green"}, {"dx", 0.02}, {"scheme", {{"tic", true}}}});
  write(dir.path() / "suites" / "s.json",
        {{"name", "s"},
         {"cases",
          {{{"case", "../tg.json"},
            {"set", {{"dx", 0.05}, {"scheme.tic", false}}},
            {"expect",
             {{"errors.decay", {{"max", 0.02}}},
              {"coefficients.cd_mean", {{"min", 1.28}, {"max", 1.45}}}}}},
           {{"case", "../tg.json"}}}}});
  const Suite s = load_suite(dir.path() / "suites" / "s.json");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].name, "taylor_green");
  EXPECT_EQ(s.cases[1].name, "taylor_green-2") << "names are unique";
  EXPECT_EQ(s.cases[0].case_file, dir.path() / "tg.json");
  EXPECT_EQ(s.cases[0].case_json["dx"], 0.05);
  EXPECT_EQ(s.cases[0].case_json["scheme"]["tic"], false);
  EXPECT_EQ(s.cases[1].case_json["dx"], 0.02);
  ASSERT_EQ(s.cases[0].expect.size(), 2u);
  EXPECT_EQ(s.cases[0].expect[0], (Expectation{"coefficients.cd_mean", 1.28, 1.45}));
  EXPECT_EQ(s.cases[0].expect[1], (Expectation{"errors.decay", std::nullopt, 0.02}));
  EXPECT_EQ(s.cases[0].expect[1].band(), "<= 0.02");
}

TEST(ValidationSuite, ErrorsNameTheFileAndTheJsonPointer) {
  test::TempDir dir;
  write(dir.path() / "tg.json", {{"name", "tg"}});
  const auto message = [&](const json& doc) -> std::string {
    try {
      parse_suite(doc, dir.path(), "suite.json");
    } catch (const SuiteError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message({{"cases", json::array()}}), "suite.json: /name: is required");
  EXPECT_EQ(message({{"name", "x"}, {"cases", json::array()}}),
            "suite.json: /cases: must be a non-empty array");
  EXPECT_EQ(message({{"name", "x"}, {"cases", {{{"case", "tg.json"}, {"expcet", {}}}}}}),
            "suite.json: /cases/0/expcet: unknown member");
  EXPECT_EQ(message({{"name", "x"}, {"cases", {{{"case", "missing.json"}}}}})
                .find("suite.json: /cases/0/case: cannot read"),
            0u);
  EXPECT_EQ(message({{"name", "x"},
                     {"cases", {{{"case", "tg.json"}, {"expect", {{"a.b", {{"mn", 1}}}}}}}}}),
            "suite.json: /cases/0/expect/a.b/mn: unknown member");
  EXPECT_EQ(
      message({{"name", "x"},
               {"cases", {{{"case", "tg.json"}, {"expect", {{"a", {{"min", 2}, {"max", 1}}}}}}}}}),
      "suite.json: /cases/0/expect/a: min is above max");
  EXPECT_EQ(message({{"name", "x"},
                     {"cases", {{{"case", "tg.json"}, {"expect", {{"a", json::object()}}}}}}}),
            "suite.json: /cases/0/expect/a: needs a min, a max or both");
}

TEST(ValidationSuite, ExpectationsHoldOnlyForNumbersInsideTheirBand) {
  const json summary = {{"errors", {{"decay", 0.01}}}, {"name", "tg"}, {"interactions_per_s", 4e7}};
  const auto checks = evaluate({{"errors.decay", std::nullopt, 0.02},
                                {"errors.decay", std::nullopt, 1e-12},
                                {"interactions_per_s", 2e7, std::nullopt},
                                {"interactions_per_s", 5e7, std::nullopt},
                                {"coefficients.cd_mean", 1.28, 1.45},
                                {"name", 0.0, 1.0}},
                               summary);
  ASSERT_EQ(checks.size(), 6u);
  EXPECT_TRUE(checks[0].passed);
  EXPECT_FALSE(checks[1].passed);
  EXPECT_EQ(checks[1].note, "0.01 > 1e-12");
  EXPECT_TRUE(checks[2].passed);
  EXPECT_FALSE(checks[3].passed);
  EXPECT_EQ(checks[3].note, "4e+07 < 5e+07");
  EXPECT_FALSE(checks[4].passed);
  EXPECT_EQ(checks[4].note, "not in the summary");
  EXPECT_FALSE(checks[5].value.has_value());
  EXPECT_FALSE(checks[5].passed);
}

CaseOutcome cylinder_outcome(JobState state) {
  CaseOutcome c;
  c.spec.name = "cylinder_re100";
  c.spec.case_file = "cases/cylinder_re100.json";
  c.spec.expect = {{"coefficients.cd_mean", 1.28, 1.45},
                   {"coefficients.cl_amplitude", 0.22, 0.40},
                   {"errors.decay", std::nullopt, 0.02}};
  c.job_id = "job-3";
  c.state = state;
  for (int k = 0; k < 50; ++k) {
    auto s = cylinder_sample(k, 1.35, 0.3 * std::sin(0.3 * k));
    s.errors = {{"decay", 0.001 * k}};
    c.samples.push_back({0.1 * k, s});
  }
  if (state == JobState::kSucceeded) {
    c.summary = {{"coefficients", {{"cd_mean", 1.36}, {"cl_amplitude", 0.5}}},
                 {"errors", {{"decay", 0.01}}}};
    c.checks = evaluate(c.spec.expect, c.summary);
  } else {
    c.error = "blow-up at t = 1";
    for (const auto& e : c.spec.expect)
      c.checks.push_back({e, std::nullopt, false, "the job failed"});
  }
  return c;
}

TEST(Report, FiguresCarryTheBandsOfTheirExpectations) {
  const auto figures = figures_of(cylinder_outcome(JobState::kSucceeded));
  std::map<std::string, Figure> by_stem;
  for (const auto& f : figures) by_stem[f.stem] = f.figure;
  ASSERT_TRUE(by_stem.contains("cylinder-cd"));
  ASSERT_TRUE(by_stem.contains("cylinder-cl"));
  ASSERT_TRUE(by_stem.contains("errors-decay"));
  EXPECT_FALSE(by_stem.contains("diagnostics-max_speed")) << "with bodies, C_D/C_L are shown";
  const auto& cd = by_stem["cylinder-cd"];
  ASSERT_EQ(cd.series.size(), 3u);
  EXPECT_EQ(cd.series[0].label, "C_D");
  EXPECT_EQ(cd.series[0].y.size(), 50u);
  ASSERT_EQ(cd.bands.size(), 1u);
  EXPECT_EQ(cd.bands[0].min, 1.28);
  EXPECT_EQ(cd.bands[0].max, 1.45);
  const auto& cl = by_stem["cylinder-cl"];
  ASSERT_EQ(cl.bands.size(), 2u) << "an amplitude band on both sides of zero";
  EXPECT_EQ(cl.bands[1].min, -0.40);
  EXPECT_EQ(cl.bands[1].max, -0.22);
  ASSERT_EQ(by_stem["errors-decay"].bands.size(), 1u);
  EXPECT_EQ(by_stem["errors-decay"].bands[0].max, 0.02);
}

TEST(Report, WritesTableMarkdownPlotsResultsAndJUnit) {
  SuiteOutcome o;
  o.name = "reference";
  o.cases = {cylinder_outcome(JobState::kSucceeded), cylinder_outcome(JobState::kFailed)};
  o.cases[1].spec.name = "cylinder_failed";
  EXPECT_FALSE(o.passed());
  EXPECT_EQ(o.failed_cases(), 2u) << "cl_amplitude 0.5 is outside [0.22, 0.4]";

  const auto table = result_table(o);
  ASSERT_GE(table.size(), 8u);
  EXPECT_EQ(table[0].find("CASE"), 0u);
  std::string all;
  for (const auto& l : table) all += l + "\n";
  EXPECT_NE(all.find("coefficients.cl_amplitude"), std::string::npos);
  EXPECT_NE(all.find("FAIL (0.5 > 0.4)"), std::string::npos) << all;
  EXPECT_NE(all.find("FAIL (blow-up at t = 1)"), std::string::npos) << all;

  test::TempDir dir;
  const auto report = write_report(o, dir.path() / "report");
  const std::string md = test::read_file(report);
  EXPECT_NE(md.find("**FAILED**: 0 of 2 cases passed"), std::string::npos) << md;
  EXPECT_NE(md.find("![cylinder: drag coefficient](cylinder_re100-cylinder-cd.svg)"),
            std::string::npos)
      << md;
  const std::string svg = test::read_file(dir.path() / "report" / "cylinder_re100-cylinder-cd.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  const json results = json::parse(test::read_file(dir.path() / "report" / "results.json"));
  EXPECT_EQ(results["passed"], false);
  EXPECT_EQ(results["cases"][0]["checks"][1]["value"], 0.5);

  const std::string xml = junit_xml(o);
  EXPECT_NE(xml.find("<testsuite name=\"reference\" tests=\"8\" failures=\"5\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("classname=\"reference.cylinder_re100\" name=\"coefficients.cd_mean\""),
            std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"coefficients.cl_amplitude: 0.5 &gt; 0.4"),
            std::string::npos)
      << xml;
}

TEST(PlotFile, WritesSvgAndPng) {
  test::TempDir dir;
  Figure f{"title", "t", "y", {{"s", {0, 1, 2}, {1, 3, 2}}}, {{"band", 1.5, std::nullopt}}};
  write_plot(f, dir.path() / "a.svg");
  write_plot(f, dir.path() / "a.png");
  EXPECT_NE(test::read_file(dir.path() / "a.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(test::read_file(dir.path() / "a.png").substr(1, 3), "PNG");
  EXPECT_THROW(write_plot(f, dir.path() / "no" / "such" / "a.svg"), std::runtime_error);
}

TEST(Sha256, MatchesTheKnownDigest) {
  Sha256 d;
  d.update("ab");
  d.update("c");
  EXPECT_EQ(d.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace sph::client
