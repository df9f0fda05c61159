// The report writer (reactive/control/run_report.h) on runs made in process: what it draws
// comes from the run's result and its messages (a lane per agent, a mark per failure with who
// fixed it, the help between agents, the executors' troubles), and text from the run is
// escaped. tests/cli/report_test.cpp renders it in a browser.
#include "reactive/control/run_report.h"

#include <catch2/catch.hpp>
#include <regex>

#include "core/file_io.h"
#include "parser/parser.h"
#include "reactive/transport/bus.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

int count(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

struct Run {
  SimulateResult result;
  std::vector<Message> messages;
};

Run run_team(Composition composition) {
  const std::string domain = (test::source_dir() / "domains/mars/domain.pddl").string();
  const std::string problem = (test::source_dir() / "problems/mars/team.pddl").string();
  const sas::PddlText pddl{domain, problem, read_file(domain), read_file(problem)};
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  options.parties.composition = composition;
  options.scenario =
      read_scenario((test::source_dir() / "problems/mars/team-scenario.json").string(),
                    parsed.domain, parsed.problem, options.max_ticks);
  Run run;
  InProcessBus bus([&](const Message& m) { run.messages.push_back(m); });
  ResourceLimits limits(std::nullopt, std::nullopt);
  run.result = simulate(pddl, options, bus, limits);
  return run;
}

}  // namespace

TEST_CASE("report: lanes, failures, help and the plan from a run's messages",
          "[reactive][report]") {
  const Run run = run_team(Composition::Parties);
  REQUIRE(run.result.goal_reached);
  RunReportInput input;
  input.command = "mars simulate";
  input.result = run.result;
  input.agents = {"rover-a", "rover-b", "lander-l"};
  input.messages = run.messages;
  const std::string html = run_report_html(input);
  CHECK(count(html, "<g class=\"lane\" data-agent=") == 3);
  CHECK(count(html, "<g class=\"failure\" ") == static_cast<int>(run.result.failures.size()));
  CHECK(count(html, "data-fixed-by=\"other-agent\"><title>[^<]*lander-l") == 1);  // by whom
  CHECK(count(html,
              "<g class=\"help help-request\" data-tick=\"\\d+\" data-from=\"rover-a\" "
              "data-to=\"lander-l\"") == 1);
  CHECK(count(html, "<g class=\"new-plan\"") == run.result.plans_made);
  // The first plan's schedule: one bar per step, at its tick.
  CHECK(count(html, "<rect class=\"planned\"") == static_cast<int>(run.result.planned.size()));
  REQUIRE_FALSE(run.result.planned.empty());
  CHECK(run.result.planned.front().start == 0);
  CHECK(count(html, "<table id=\"failures\">") == 1);
}

TEST_CASE("report: one monitor's failures get a lane of their own", "[reactive][report]") {
  const Run run = run_team(Composition::OneMonitor);
  REQUIRE(run.result.goal_reached);
  RunReportInput input;
  input.result = run.result;
  input.agents = {"rover-a", "rover-b", "lander-l"};
  input.messages = run.messages;
  const std::string html = run_report_html(input);
  CHECK(count(html, "<g class=\"lane\" data-agent=\"monitor\"") == 1);
  CHECK(count(html, "<g class=\"failure\" [^>]*data-agent=\"monitor\"") ==
        static_cast<int>(run.result.failures.size()));
}

TEST_CASE("report: what the run says is escaped", "[reactive][report]") {
  RunReportInput input;
  input.command = "mars <run>";
  input.problem_file = "a&b.pddl";
  input.agents = {"r<1>"};
  input.result.ticks = 1;
  input.result.reason = "<script>alert(1)</script>";
  input.result.timeline = {{"r<1>", "f"}};
  input.result.failures = {{0, "r<1>", "\"quoted\" & <b>", FixedBy::NotFixed, 0, 0}};
  const std::string html = run_report_html(input);
  CHECK(html.find("<script>") == std::string::npos);
  CHECK(html.find("&lt;script&gt;") != std::string::npos);
  CHECK(html.find("data-agent=\"r&lt;1&gt;\"") != std::string::npos);
  CHECK(html.find("&quot;quoted&quot; &amp; &lt;b&gt;") != std::string::npos);
  CHECK(html.find("a&amp;b.pddl") != std::string::npos);
}
