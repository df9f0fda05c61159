// Reactive repair that pays off on teams no one here wrote: a failure that comes back moves
// up the paper's order instead of looping, help is found where it is (and proved absent
// cheaply), a change nothing needs is no failure, a broken causal link is noticed the tick
// it breaks, and MA-PDDL teams are teams.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "parser/parser.h"
#include "reactive/agents/team.h"
#include "reactive/control/simulate.h"
#include "reactive/transport/bus.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

sas::PddlText pddl_of(const std::filesystem::path& domain, const std::filesystem::path& problem) {
  return {domain.string(), problem.string(), read_file(domain.string()),
          read_file(problem.string())};
}

SimulateResult run(const sas::PddlText& pddl, const SimulateOptions& options,
                   std::vector<Message>* log = nullptr) {
  InProcessBus transport([&](const Message& m) {
    if (log) log->push_back(m);
  });
  ResourceLimits limits(std::nullopt, std::nullopt);
  return simulate(pddl, options, transport, limits);
}

std::vector<std::string> agents_of(const sas::PddlText& pddl, const AgentSpec& spec) {
  sas::Task no_task;
  return resolve_agents(spec, pddl, no_task);
}

// The longest run of failures, one after the other, that say the same.
int longest_repeat(const SimulateResult& result) {
  int longest = 0, run_length = 0;
  for (std::size_t k = 0; k < result.failures.size(); ++k) {
    run_length = k > 0 && result.failures[k].what == result.failures[k - 1].what &&
                         result.failures[k].agent == result.failures[k - 1].agent
                     ? run_length + 1
                     : 1;
    longest = std::max(longest, run_length);
  }
  return longest;
}

ScenarioEvent no_effect(int tick, const std::string& action, int times) {
  ScenarioEvent e;
  e.tick = tick;
  e.kind = ScenarioEvent::Kind::NoEffect;
  e.action = action;
  e.times = times;
  e.key = "test";
  return e;
}

ScenarioEvent set_atom(int tick, const std::string& atom, bool value) {
  ScenarioEvent e;
  e.tick = tick;
  e.atom = atom;
  e.value = value;
  e.key = "test";
  return e;
}

#define BENCHMARKS_OR_SKIP(root)                                    \
  const auto root = test::benchmarks_dir();                         \
  if (!root) {                                                      \
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped"); \
    return;                                                         \
  }

}  // namespace

TEST_CASE("satellite p05, seed 1: a step without effect no longer loops on the plan's end",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto pddl = pddl_of(*root / "satellite/domain.pddl", *root / "satellite/p05.pddl");
  SimulateOptions options;
  options.parties.team = agents_of(pddl, {{}, {"satellite"}});
  options.random = {0.1, 0.05, 1};
  options.max_ticks = 200;
  const SimulateResult result = run(pddl, options);
  CHECK(result.goal_reached);
  CHECK(result.ticks < 100);
  // Retry, go around or retry twice, go around, ask, replan three times at most: never more
  // of the same in a row.
  CHECK(longest_repeat(result) <= 8);
  for (const FailureRecord& f : result.failures) CHECK(f.what != "plan ended without the goal");
}

TEST_CASE(
    "rovers p03: an actuator that never works is retried once, then the other rover is "
    "asked",
    "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto pddl = pddl_of(*root / "rovers/domain.pddl", *root / "rovers/p03.pddl");
  SimulateOptions options;
  options.parties.team = agents_of(pddl, {{}, {"rover"}});
  const std::string broken = "(navigate rover0 waypoint1 waypoint0)";
  options.scenario = {no_effect(0, broken, 60)};
  std::vector<Message> log;
  const SimulateResult result = run(pddl, options, &log);
  CHECK(result.goal_reached);
  int tries = 0;
  bool asked_rover1 = false;
  for (const Message& m : log) {
    if (m.kind == MessageKind::Act && m.body["action"] == broken) ++tries;
    if (m.kind == MessageKind::HelpRequest && m.from == "rover0" && m.to == "rover1")
      asked_rover1 = true;
  }
  // The first time, then again while nothing goes around it (twice), then once more after
  // the last look for a way around; then rover 1 does the job.
  CHECK(tries <= 4);
  CHECK(asked_rover1);
  REQUIRE_FALSE(result.failures.empty());
  CHECK(result.failures.size() <= 4);
  CHECK(result.failures.back().fixed_by == FixedBy::OtherAgent);
  for (std::size_t k = 0; k + 1 < result.failures.size(); ++k)
    CHECK(result.failures[k].fixed_by == FixedBy::Retry);
}

TEST_CASE("rovers p03: when nobody can stand in for a broken actuator the run ends, not loops",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto pddl = pddl_of(*root / "rovers/domain.pddl", *root / "rovers/p03.pddl");
  SimulateOptions options;
  options.parties.team = agents_of(pddl, {{}, {"rover"}});
  // Only rover 1 reaches waypoint 2 (its soil), and only by this road.
  options.scenario = {no_effect(0, "(navigate rover1 waypoint3 waypoint2)", 1000)};
  const SimulateResult result = run(pddl, options);
  CHECK_FALSE(result.goal_reached);
  CHECK(result.ticks < 20);  // long before --max-ticks
  CHECK(result.reason.find("came back after every means") != std::string::npos);
}

TEST_CASE("rovers p04: a rock sample the task has none of, and no step needs, is no failure",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto pddl = pddl_of(*root / "rovers/domain.pddl", *root / "rovers/p04.pddl");
  SimulateOptions options;
  options.parties.team = agents_of(pddl, {{}, {"rover"}});
  options.scenario = {set_atom(1, "(at_rock_sample waypoint0)", true)};
  const SimulateResult result = run(pddl, options);
  CHECK(result.goal_reached);
  CHECK(result.failures.empty());
  CHECK(result.plans_made == 1);
  CHECK(result.ticks == result.makespan);
}

TEST_CASE("logistics00 p04: a package that falls out of its truck is noticed the tick it falls",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto pddl = pddl_of(*root / "logistics00/domain.pddl", *root / "logistics00/p04.pddl");
  SimulateOptions options;
  options.parties.team = agents_of(pddl, {{}, {"truck", "airplane"}});
  // Truck 1 loads obj12 at tick 0; the package is back on the ground at tick 1.
  std::vector<Message> plain;
  REQUIRE(run(pddl, options, &plain).goal_reached);
  int loaded_at = -1;
  for (const Message& m : plain)
    if (m.kind == MessageKind::Act && m.body["action"] == "(load-truck obj12 tru1 pos1)")
      loaded_at = m.tick;
  REQUIRE(loaded_at >= 0);
  options.scenario = {set_atom(loaded_at + 1, "(in obj12 tru1)", false),
                      set_atom(loaded_at + 1, "(at obj12 pos1)", true)};
  std::vector<Message> log;
  const SimulateResult result = run(pddl, options, &log);
  CHECK(result.goal_reached);
  REQUIRE_FALSE(result.failures.empty());
  CHECK(result.failures[0].tick == loaded_at + 1);
  CHECK(result.failures[0].agent == "tru1");
  CHECK(result.failures[0].what.find("(in obj12 tru1)") != std::string::npos);
  CHECK(result.failures[0].fixed_by != FixedBy::Replan);
}

TEST_CASE("CoDMAP MA-PDDL: simulate without --agents runs one party per :agent object",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  const auto ma = root->parent_path() / "benchmarks-ma";
  if (!std::filesystem::is_directory(ma)) {
    WARN("benchmarks-ma not found next to the benchmarks: skipped");
    return;
  }
  test::TempDir dir;
  const auto out = test::run_mars(
      {"-q", "simulate", (ma / "rovers/domain.pddl").string(), (ma / "rovers/p01.pddl").string()});
  REQUIRE(out.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(out.out);
  CHECK(summary["status"] == "goal-reached");
  std::vector<std::string> parties;
  for (const auto& [name, line] : summary["per_agent"].items()) parties.push_back(name);
  CHECK(parties == std::vector<std::string>{"rover0", "rover1", "rover2", "rover3"});
}

TEST_CASE("rovers p08, rover 1's camera lost: help is found, rover 3's, and asked for",
          "[reactive][escalation][benchmarks]") {
  BENCHMARKS_OR_SKIP(root);
  test::TempDir dir;
  const std::string domain = (*root / "rovers/domain.pddl").string();
  const std::string problem = (*root / "rovers/p08.pddl").string();
  REQUIRE(test::run_mars({"-q", "plan", domain, problem, "--agent-type", "rover", "--team-dir",
                          dir.path().string(), "-o", (dir / "plan.json").string()})
              .exit_code == 0);
  for (const char* rover : {"rover0", "rover1", "rover2", "rover3"})
    REQUIRE(test::run_mars({"-q", "extend", (dir / (std::string(rover) + ".json")).string(), "-o",
                            (dir / (std::string(rover) + ".mars")).string()})
                .exit_code == 0);
  // The observed initial state: the problem without rover 1's imaging.
  std::string text = read_file(problem);
  const std::string camera = "(equipped_for_imaging rover1)";
  REQUIRE(text.find(camera) != std::string::npos);
  text.erase(text.find(camera), camera.size());
  write_file_atomically((dir / "seen.pddl").string(), text);
  const auto need = test::run_mars({"-q", "repair", (dir / "rover1.mars").string(), "--state-pddl",
                                    (dir / "seen.pddl").string()});
  CHECK(need.exit_code == 12);
  const nlohmann::json answer = nlohmann::json::parse(need.out);
  CHECK(answer["status"] == "needs-help");
  REQUIRE(answer.contains("help"));
  CHECK_FALSE(answer["help"].empty());
  write_file_atomically((dir / "need.json").string(), need.out);
  const auto helped = test::run_mars(
      {"-q", "assist", "--helper", (dir / "rover0.mars").string(), "--helper",
       (dir / "rover2.mars").string(), "--helper", (dir / "rover3.mars").string(), "--state-pddl",
       (dir / "seen.pddl").string(), "--request", (dir / "need.json").string()});
  REQUIRE(helped.exit_code == 0);
  const nlohmann::json assist = nlohmann::json::parse(helped.out);
  CHECK(assist["status"] == "helped");
  CHECK(assist["chosen"] == "rover3");
}

TEST_CASE("an action without effect is not tried again once the world has changed under it",
          "[reactive][escalation]") {
  const auto pddl = pddl_of(test::source_dir() / "domains/mars/domain.pddl",
                            test::source_dir() / "problems/mars/team.pddl");
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  const std::string move = "(navigate rover-a w2 w1)";
  std::string where;
  SECTION("an event did what it was to do: the step is done, no failure") { where = "w1"; }
  SECTION("an event broke its precondition: repaired from there, never refused by the world") {
    where = "w3";
  }
  options.scenario = {no_effect(0, move, 1), set_atom(1, "(at rover-a w2)", false),
                      set_atom(1, "(at rover-a " + where + ")", true)};
  std::vector<Message> log;
  const SimulateResult result = run(pddl, options, &log);
  CHECK(result.goal_reached);
  int tries = 0;
  for (const Message& m : log) {
    if (m.kind == MessageKind::Act && m.body["action"] == move) ++tries;
    INFO(m.to_json().dump());
    CHECK_FALSE((m.kind == MessageKind::Event && m.body.contains("refused")));
  }
  for (const auto& f : result.failures) CHECK(f.what != "no effect: " + move);
  if (where == "w1") CHECK(tries == 1);
}
