// `mars run` with executors outside mars: the reference executor of examples/executor/ as
// separate Python processes over stdin/stdout, running the Mars team and a benchmark team
// through failures they inject themselves. What must hold: the goal is reached in the world
// the executors report, the executors' own worlds agree with it (checked against the PDDL
// by the validator), and an executor that is missing, late, malformed, silent or killed is
// handled as docs/messages.md says, with its exit code and never a hang.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "parser/parser.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"

using namespace mars;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kDomain = (test::source_dir() / "domains/mars/domain.pddl").string();
const std::string kTeam = (test::source_dir() / "problems/mars/team.pddl").string();
const std::string kScenario = (test::source_dir() / "problems/mars/team-scenario.json").string();
const std::string kAgents = "--agents=rover-a,rover-b,lander-l";
constexpr std::chrono::seconds kLimit{240};  // far above any of these runs: a hang, not a slow run

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// The reference executor's command line with `flags`.
std::string executor(const std::string& flags) {
  return "python3 " + quoted((test::source_dir() / "examples/executor/mars_executor.py").string()) +
         " " + flags;
}

bool python_missing() { return std::system("python3 -c 'import json' >/dev/null 2>&1") != 0; }

#define SKIP_WITHOUT_PYTHON()                  \
  if (python_missing()) {                      \
    WARN("skipped: python3 is not installed"); \
    return;                                    \
  }

// The fixes of a summary's failure list, in order: (agent, fixed_by).
std::vector<std::pair<std::string, std::string>> fixes_of(const json& summary) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const json& f : summary["failure_list"]) out.emplace_back(f["agent"], f["fixed_by"]);
  return out;
}

// Whether the goal of DOMAIN/PROBLEM holds in the world of `atoms` (every other atom false),
// by the validator, from the PDDL itself.
bool goal_holds_in(const std::string& domain, const std::string& problem,
                   const std::vector<std::string>& atoms) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(test::read_text(domain), domain, test::read_text(problem), problem);
  validate::Execution world(parsed.domain, parsed.problem);
  for (const std::string& atom : world.true_atoms()) world.set_atom(atom, false);
  for (const std::string& atom : atoms) world.set_atom(atom, true);
  return world.goal_holds();
}

json world_of(const fs::path& file) {
  INFO("an executor's world file " << file);
  REQUIRE(fs::exists(file));
  return json::parse(test::read_text(file));
}

std::vector<std::string> atoms_of(const json& world) {
  return world["atoms"].get<std::vector<std::string>>();
}

// The events of `kind` "event" in an events file with `outcome` from an executor.
std::vector<json> executor_events(const fs::path& events, const std::string& outcome) {
  std::vector<json> out;
  std::istringstream in(test::read_text(events));
  for (std::string line; std::getline(in, line);) {
    const json m = json::parse(line);
    if (m["kind"] == "event" && m["body"].value("outcome", "") == outcome) out.push_back(m);
  }
  return out;
}

}  // namespace

TEST_CASE("run: the Mars team with one executor for the team, through the scenario's failures",
          "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  const auto r =
      test::run_mars_within({"-q", "run", kDomain, kTeam, kAgents, "--events",
                             (dir / "events.jsonl").string(), "--executor-cmd",
                             executor("--scenario " + quoted(kScenario) + " --world-out " +
                                      quoted((dir / "world.json").string()))},
                            kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK(summary["executors"] == "stdio");
  // The executor injected the scenario's failures in its own world: the team met them and
  // fixed them as it does in the simulation of the same scenario.
  const auto simulated =
      test::run_mars({"-q", "simulate", kDomain, kTeam, kAgents, "--scenario", kScenario});
  REQUIRE(simulated.exit_code == 0);
  const json simulated_summary = json::parse(simulated.out);
  CHECK(fixes_of(summary) == fixes_of(simulated_summary));
  CHECK(fixes_of(summary).size() == 4);
  CHECK(summary["ticks"] == simulated_summary["ticks"]);
  // The executor's world is its own, simulated by it alone: the goal holds there, by the
  // validator, and it is the world mars believes at the end.
  const json world = world_of(dir / "world.json");
  CHECK(world["goal_holds"] == true);
  CHECK(goal_holds_in(kDomain, kTeam, atoms_of(world)));
  const auto believed = summary["world"].get<std::vector<std::string>>();
  const auto own = atoms_of(world);
  CHECK(std::set<std::string>(believed.begin(), believed.end()) ==
        std::set<std::string>(own.begin(), own.end()));
  // The rover's move that did nothing came back from the executor as its outcome.
  CHECK(executor_events(dir / "events.jsonl", "no-effect").size() == 1);
  // The run's events replay on the PDDL apart from mars's belief (`mars validate --events`):
  // every action that had its effect could run, and the goal holds at the end.
  const auto replay = test::run_mars(
      {"-q", "validate", kDomain, kTeam, "--events", (dir / "events.jsonl").string()});
  INFO(replay.out << replay.err);
  CHECK(replay.exit_code == 0);
  const json check = json::parse(replay.out);
  CHECK(check["valid"] == true);
  CHECK(check["goal_holds"] == true);
  // Every act of the run but the one without effect.
  int acts = 0;
  std::istringstream in(test::read_text(dir / "events.jsonl"));
  for (std::string line; std::getline(in, line);) acts += json::parse(line)["kind"] == "act";
  CHECK(check["actions"] == acts - 1);
}

TEST_CASE("run: the Mars team with one executor process per robot", "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd",
       executor("--agent {agent} --scenario " + quoted(kScenario) + " --world-out " +
                quoted(dir.path().string()) + "/{agent}.json")},
      kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK(fixes_of(summary).size() == 4);
  const auto believed = summary["world"].get<std::vector<std::string>>();
  const std::set<std::string> belief(believed.begin(), believed.end());
  for (const std::string agent : {"rover-a", "rover-b", "lander-l"}) {
    INFO(agent);
    const json world = world_of(dir / (agent + ".json"));
    CHECK(world["agents"] == json::array({agent}));
    CHECK(goal_holds_in(kDomain, kTeam, atoms_of(world)));
    // What each robot knows of itself is what mars believes of it.
    const auto mine = atoms_of(world);
    for (const std::string& atom : mine)
      if (atom.find(" " + agent) != std::string::npos) CHECK(belief.count(atom) == 1);
    for (const std::string& atom : believed)
      if (atom.find(" " + agent) != std::string::npos)
        CHECK(std::find(mine.begin(), mine.end(), atom) != mine.end());
  }
}

TEST_CASE("run: an executor that reports the world as it was at dispatch does not stall the team",
          "[run][benchmarks]") {
  SKIP_WITHOUT_PYTHON();
  const auto root = test::benchmarks_dir();
  if (!root) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // logistics00 p05: the airplane waits for the trucks' unloads. The executor's outcomes
  // carry the whole world as it was before the action ran: a world of its time, which mars
  // reads as such (the world, then the action on it), not as an action without effect that
  // the others would wait for until --max-ticks.
  const std::string domain = (*root / "logistics00/domain.pddl").string();
  const std::string problem = (*root / "logistics00/p05.pddl").string();
  const auto r =
      test::run_mars_within({"-q", "run", domain, problem, "--agent-type", "truck,airplane",
                             "--max-ticks", "60", "--executor-cmd", executor("--stale-world")},
                            kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK(summary["failures"] == 0);
  CHECK(summary["ticks"].get<int>() <= summary["makespan"].get<int>() + 1);
  CHECK(goal_holds_in(domain, problem, summary["world"].get<std::vector<std::string>>()));
}

TEST_CASE(
    "run: a benchmark team (rovers p03) with an executor per rover, actions failing at random",
    "[run][benchmarks]") {
  SKIP_WITHOUT_PYTHON();
  const auto root = test::benchmarks_dir();
  if (!root) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const std::string domain = (*root / "rovers/domain.pddl").string();
  const std::string problem = (*root / "rovers/p03.pddl").string();
  int failures = 0;
  for (const int seed : {1, 2}) {
    INFO("seed " << seed);
    test::TempDir dir;
    const auto r = test::run_mars_within(
        {"-q", "run", domain, problem, "--agent-type", "rover", "--executor-cmd",
         executor("--agent {agent} --no-effect-rate 0.3 --seed " + std::to_string(seed) +
                  " --world-out " + quoted(dir.path().string()) + "/{agent}.json")},
        kLimit);
    INFO(r.err);
    REQUIRE_FALSE(r.timed_out);
    REQUIRE(r.exit_code == 0);
    const json summary = json::parse(r.out);
    failures += static_cast<int>(summary["failures"].get<int>());
    CHECK(goal_holds_in(domain, problem, summary["world"].get<std::vector<std::string>>()));
    for (const std::string agent : {"rover0", "rover1"})
      CHECK(goal_holds_in(domain, problem, atoms_of(world_of(dir / (agent + ".json")))));
  }
  CHECK(failures > 0);
}

TEST_CASE("run: an executor killed during the run: its agent is lost, the others finish", "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  // Rover B's executor dies at its first action; rover A can do B's part (the soil at w4).
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--events", (dir / "events.jsonl").string(),
       "--executor-cmd",
       "if [ {agent} = rover-b ]; then " + executor("--agent {agent} --die-at-tick 0") + "; else " +
           executor("--agent {agent}") + "; fi"},
      kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK(summary["lost"] == json::array({"rover-b"}));
  const auto gone = executor_events(dir / "events.jsonl", "gone");
  REQUIRE(gone.size() == 1);
  CHECK(gone[0]["body"]["executor"] == "rover-b");
  CHECK_THAT(gone[0]["body"]["why"].get<std::string>(), Catch::Contains("exited with code 3"));
  // The team planned again without rover B.
  bool replanned_without = false;
  std::istringstream in(test::read_text(dir / "events.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const json m = json::parse(line);
    if (m["kind"] == "new-plan" && m["body"].contains("without"))
      replanned_without |= m["body"]["without"] == json::array({"rover-b"});
  }
  CHECK(replanned_without);
}

TEST_CASE("run: the only executor killed: the run ends with exit 35, naming it", "[run]") {
  SKIP_WITHOUT_PYTHON();
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd", executor("--die-at-tick 1")},
      kLimit);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 35);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "failed");
  CHECK_THAT(summary["reason"].get<std::string>(), Catch::Contains("gone"));
}

TEST_CASE("run: a late answer is no outcome, the late answer is dropped, the run goes on",
          "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  // Rover A's first action is answered 1.5 s after its deadline of 1 s.
  const auto r =
      test::run_mars_within({"-q", "run", kDomain, kTeam, kAgents, "--deadline", "1", "--events",
                             (dir / "events.jsonl").string(), "--executor-cmd",
                             "if [ {agent} = rover-a ]; then " +
                                 executor("--agent {agent} --late-at-tick 0 --late-by 1.5") +
                                 "; else " + executor("--agent {agent}") + "; fi"},
                            kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  const auto late = executor_events(dir / "events.jsonl", "late");
  REQUIRE(!late.empty());
  CHECK(late[0]["body"]["executor"] == "rover-a");
  CHECK(late[0]["body"]["action"] == "(navigate rover-a w2 w1)");
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK_FALSE(summary.contains("lost"));
  // No outcome is not "no effect": the world was sensed again after the late answer, and
  // the move had run (late), so nothing failed.
  CHECK(summary["failures"].get<int>() == 0);
}

TEST_CASE("run: one executor for the team late once is one miss, not one per agent", "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  // One executor runs the three agents; its first answer comes 1.5 s after its deadline of
  // 2 s, and the answers it owes for the other agents of that tick queue behind it: every
  // answer of the tick is late. That is one tick missed (of two allowed), not two answers.
  const auto r =
      test::run_mars_within({"-q", "run", kDomain, kTeam, kAgents, "--deadline", "2",
                             "--max-missed", "2", "--events", (dir / "events.jsonl").string(),
                             "--executor-cmd", executor("--late-at-tick 0 --late-by 1.5")},
                            kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(summary["status"] == "goal-reached");
  CHECK_FALSE(summary.contains("lost"));
  // The late answers were no outcome: the world was sensed again, and the goal holds there.
  CHECK(executor_events(dir / "events.jsonl", "late").size() >= 2);
}

TEST_CASE("run: a malformed answer is no outcome, the run goes on", "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--events", (dir / "events.jsonl").string(),
       "--executor-cmd", executor("--malformed-at-tick 0")},
      kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  const auto malformed = executor_events(dir / "events.jsonl", "malformed");
  REQUIRE(malformed.size() == 1);
  CHECK_THAT(malformed[0]["body"]["why"].get<std::string>(), Catch::Contains("not JSON"));
  CHECK(json::parse(r.out)["status"] == "goal-reached");
}

TEST_CASE("run: an executor that stops answering is taken as gone after the answers it missed",
          "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  // The lander's executor sleeps 60 s on its first action: three deadlines of 1 s pass,
  // mars stops it and the rovers go on without the lander (they do not need it to move).
  const auto r =
      test::run_mars_within({"-q", "run", kDomain, kTeam, kAgents, "--deadline", "1", "--events",
                             (dir / "events.jsonl").string(), "--executor-cmd",
                             "if [ {agent} = rover-b ]; then " +
                                 executor("--agent {agent} --late-at-tick 0 --late-by 60") +
                                 "; else " + executor("--agent {agent}") + "; fi"},
                            kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.seconds < 50);  // it did not wait for the sleeping executor
  const json summary = json::parse(r.out);
  CHECK(summary["lost"] == json::array({"rover-b"}));
  // Three ticks with an answer missed (a late dispatch, then the senses it owed since).
  std::set<int> late_ticks;
  for (const json& e : executor_events(dir / "events.jsonl", "late"))
    late_ticks.insert(e["tick"].get<int>());
  CHECK(late_ticks.size() == 3);
  CHECK(r.exit_code == 0);
  CHECK(summary["status"] == "goal-reached");
}

TEST_CASE("run: a missing executor, another protocol version and bad usage stop it first",
          "[run]") {
  SKIP_WITHOUT_PYTHON();
  // A command that exits at once: exit 35, naming the agent and how it ended.
  auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd", "no-such-robot-driver {agent}"},
      kLimit);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 35);
  CHECK_THAT(r.err, Catch::Contains("rover-a") && Catch::Contains("exited with code 127"));
  // One that never says ready: exit 35 after --wait-executors.
  r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--wait-executors", "1", "--executor-cmd", "sleep 30"},
      kLimit);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 35);
  CHECK(r.seconds < 20);
  CHECK_THAT(r.err, Catch::Contains("did not say ready within 1 s"));
  // Another version of the protocol: exit 34.
  r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd",
       "python3 -c 'import sys; sys.stdin.readline(); print(\"{\\\"type\\\": \\\"ready\\\", "
       "\\\"version\\\": 2, \\\"agents\\\": [\\\"rover-a\\\",\\\"rover-b\\\",\\\"lander-l\\\"]}\", "
       "flush=True); sys.stdin.read()'"},
      kLimit);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 34);
  CHECK_THAT(r.err, Catch::Contains("version 2"));
  // Ready for other agents than asked: exit 35.
  r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd", executor("--agent rover-a")},
      kLimit);
  REQUIRE_FALSE(r.timed_out);
  CHECK(r.exit_code == 35);
  CHECK_THAT(r.err, Catch::Contains("not for rover-b"));
  // No executor, or two kinds: exit 36.
  CHECK(test::run_mars({"-q", "run", kDomain, kTeam, kAgents}).exit_code == 36);
  CHECK(test::run_mars({"-q", "run", kDomain, kTeam, kAgents, "--executor-cmd", "x",
                        "--executor-broker", "mqtt://localhost:1"})
            .exit_code == 36);
}

TEST_CASE("run: a sensor reports the storm the robot does not see, and the robot goes around",
          "[run]") {
  SKIP_WITHOUT_PYTHON();
  test::TempDir dir;
  const std::string paper = (test::source_dir() / "problems/mars/paper.pddl").string();
  const std::string storm =
      (test::source_dir() / "problems/mars/scenarios/blocked-path.json").string();
  // The rover senses only itself; a weather sensor sees the road w2-w1 close at tick 0.
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, paper, "--agents=rover-a", "--events", (dir / "events.jsonl").string(),
       "--executor-cmd",
       executor("--sense own --world-out " + quoted((dir / "rover.json").string())), "--sensor-cmd",
       executor("--sensor --scenario " + quoted(storm))},
      kLimit);
  INFO(r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  CHECK(fixes_of(summary) ==
        std::vector<std::pair<std::string, std::string>>{{"rover-a", "t-prime"}});
  // The sensor's report is in the events, and the rover took the detour through w3.
  bool sensed = false, detour = false;
  std::istringstream in(test::read_text(dir / "events.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const json m = json::parse(line);
    if (m["kind"] == "event" && m["body"].value("atom", "") == "(path w2 w1)")
      sensed = m["body"]["value"] == false &&
               m["body"]["cause"].get<std::string>().find("sensed by") == 0;
    if (m["kind"] == "act" && m["body"]["action"] == "(navigate rover-a w2 w3)") detour = true;
  }
  CHECK(sensed);
  CHECK(detour);
  const json rover = world_of(dir / "rover.json");
  CHECK(goal_holds_in(kDomain, paper, atoms_of(rover)));
  const auto atoms = atoms_of(rover);
  CHECK(std::find(atoms.begin(), atoms.end(), "(path w2 w1)") == atoms.end());
}
