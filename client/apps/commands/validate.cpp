// sphctl validate: runs a suite (cases with expectations on their summaries), prints the
// pass/fail table, writes the Markdown report with plots and, when asked, JUnit XML.
// A case the server refuses or that cannot be run (the server unreachable) is reported as an
// error of that case; the other cases still run. Exit status 0 when every case passed, 1
// otherwise (2 for a suite file that cannot be read).
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/report.hpp"
#include "sph/client/suite.hpp"
#include "sph/client/text_plot.hpp"
#include "sph/client/validation.hpp"

namespace sph::ctl {

Command add_validate(CLI::App& app, Context& ctx) {
  struct Options {
    std::string suite, report, junit, plots = "svg";
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "validate",
      "Run a validation suite: submit its cases, wait, check their summaries; exit 1 on a failure");
  sub->footer(std::string(R"(
A suite: {"name": NAME, "cases": [{"case": PATH, "name": NAME?, "set": {KEY: VALUE, ...},
  "expect": {DOTTED.PATH: {"min": X, "max": Y}, ...}}, ...]}
Case paths are relative to the suite's folder; "set" works as submit --set; each expectation is
a dotted path into the job's summary.json ("errors.decay", "coefficients.cd_mean",
"interactions_per_s") with a min, a max or both. Shipped: cases/suites/quick.json (about a
minute), cases/suites/reference.json (the full validation).
)") + app.get_footer());
  sub->add_option("suite", o->suite, "The suite JSON file (e.g. cases/suites/quick.json)")
      ->required();
  sub->add_option("--report", o->report, "Write report.md with plots and results.json here");
  sub->add_option("--junit", o->junit, "Also write JUnit XML to this file");
  sub->add_option("--plots", o->plots, "The report's plots: svg or png")
      ->check(CLI::IsMember({"svg", "png"}))
      ->capture_default_str();
  return {
      sub, [o, &ctx] {
        const auto suite = client::load_suite(o->suite);
        ctx.note("validate " + suite.name + ": " + std::to_string(suite.cases.size()) + " cases");
        const bool bar = !ctx.json() && ctx.stderr_is_terminal();
        client::SuiteObserver observer;
        observer.submitted = [&ctx](const client::SuiteCase& c, const std::string& job) {
          ctx.note("  " + c.name + ": submitted as " + job);
        };
        if (bar) {
          const int width = std::min(40, ctx.terminal_width(true) - 50);
          observer.event = [width](const client::SuiteCase& c, const protocol::JobEvent& e) {
            const auto* p = std::get_if<protocol::ProgressInfo>(&e.body);
            if (p == nullptr || p->end_time <= 0) return;
            std::cerr << "\r\x1b[2K  " << c.name << " "
                      << client::progress_bar(e.t / p->end_time, std::max(width, 10)) << " t "
                      << client::format_number(e.t) << " / " << client::format_number(p->end_time)
                      << "  ETA " << client::format_duration(p->eta_s) << std::flush;
          };
        }
        observer.finished = [&ctx, bar](const client::CaseOutcome& c) {
          if (bar) std::cerr << "\r\x1b[2K" << std::flush;
          std::size_t ok = 0;
          for (const auto& ch : c.checks) ok += ch.passed ? 1 : 0;
          if (c.not_run) {
            ctx.note("  " + c.spec.name + ": not run (" + *c.not_run + ")  ERROR");
            return;
          }
          ctx.note("  " + c.spec.name + ": " + c.state_text() +
                   (c.error ? " (" + *c.error + ")" : "") + ", " + std::to_string(ok) + "/" +
                   std::to_string(c.checks.size()) + " expectations hold" +
                   (c.passed() ? "" : "  FAIL"));
        };
        client::ReconnectPolicy policy;
        policy.on_connection_change = [&ctx](const std::string& why) {
          ctx.warn(why.empty() ? "reconnected" : why + "; reconnecting");
        };
        const auto outcome = client::run_suite(ctx.client_options(), suite, observer, policy);
        if (ctx.json()) {
          ctx.emit(client::to_json(outcome));
        } else {
          for (const auto& line : client::result_table(outcome)) ctx.say(line);
          std::size_t not_run = 0;
          for (const auto& c : outcome.cases) not_run += c.not_run ? 1 : 0;
          ctx.say(std::string(outcome.passed() ? "PASSED" : "FAILED") + ": " +
                  std::to_string(outcome.cases.size() - outcome.failed_cases()) + " of " +
                  std::to_string(outcome.cases.size()) + " cases of " + outcome.name + " passed" +
                  (not_run > 0 ? " (" + std::to_string(not_run) + " not run)" : ""));
        }
        if (!o->report.empty()) {
          const auto file = client::write_report(outcome, o->report, "." + o->plots);
          ctx.note("report: " + file.string());
        }
        if (!o->junit.empty()) {
          client::write_junit(outcome, o->junit);
          ctx.note("JUnit XML: " + o->junit);
        }
        return outcome.passed() ? kExitOk : kExitFailed;
      }};
}

}  // namespace sph::ctl
