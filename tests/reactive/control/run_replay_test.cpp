// The replay of a run (reactive/control/run_replay.h) on the team scenario
// (problems/mars/team-scenario.json: rover A's first move does nothing, then the world
// changes): at the start of every tick the replayed world is the world Control sent, in
// both compositions. Before the one replay, the tests read "had effect" from the agents'
// `observation`, which a one-monitor team never broadcasts: every act counted, the move
// that did nothing included, and the replayed world parted from the simulated one at the
// next tick. `mars validate --events` reads the same replay.
#include "reactive/control/run_replay.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <utility>

#include "core/file_io.h"
#include "parser/parser.h"
#include "reactive/control/simulate.h"
#include "reactive/transport/bus.h"
#include "reactive/transport/protocol.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"

using namespace mars;
using namespace mars::reactive;

namespace {

const std::string kDomain = (test::source_dir() / "domains/mars/domain.pddl").string();
const std::string kProblem = (test::source_dir() / "problems/mars/team.pddl").string();
const std::string kScenario = (test::source_dir() / "problems/mars/team-scenario.json").string();

struct Run {
  pddl::ParsedTask parsed;
  SimulateResult result;
  std::vector<Message> messages;
};

Run run_team(Composition composition) {
  const sas::PddlText pddl{kDomain, kProblem, read_file(kDomain), read_file(kProblem)};
  Run run{
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file), {}, {}};
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  options.parties.composition = composition;
  options.scenario =
      read_scenario(kScenario, run.parsed.domain, run.parsed.problem, options.max_ticks);
  InProcessBus bus([&](const Message& m) { run.messages.push_back(m); });
  ResourceLimits limits(std::nullopt, std::nullopt);
  run.result = simulate(pddl, options, bus, limits);
  return run;
}

// The ticks at which the replayed world is not the world Control sent with `tick`.
std::vector<int> ticks_apart(const Run& run, const std::vector<WorldChange>& changes,
                             ReplayResult* replayed = nullptr) {
  std::map<int, std::set<std::string>> sent;
  for (const Message& m : run.messages)
    if (m.kind == MessageKind::Tick) {
      const std::vector<std::string> atoms = read_tick(m).atoms;
      sent[m.tick] = {atoms.begin(), atoms.end()};
    }
  std::vector<int> apart;
  // The world is seen at the start, then at each tick's start (its first sight with that
  // tick), then after each act of the tick.
  bool started = false;
  std::set<int> seen;
  const ReplayResult r =
      replay_changes(run.parsed.domain, run.parsed.problem, changes, false,
                     [&](int tick, const validate::Execution& world) {
                       if (!std::exchange(started, true) || !seen.insert(tick).second) return;
                       const std::vector<std::string> atoms = world.true_atoms();
                       if (std::set<std::string>(atoms.begin(), atoms.end()) != sent.at(tick))
                         apart.push_back(tick);
                     });
  if (replayed) *replayed = r;
  return apart;
}

}  // namespace

TEST_CASE("replay: an act that did nothing is not replayed, in either composition",
          "[reactive][replay]") {
  for (Composition composition : {Composition::Parties, Composition::OneMonitor}) {
    INFO(composition_name(composition));
    const Run run = run_team(composition);
    REQUIRE(run.result.goal_reached);
    const std::vector<WorldChange> changes = world_changes(run.messages);
    // Rover A's first move did nothing (the scenario): its first act is not replayed.
    const auto first = std::find_if(changes.begin(), changes.end(), [](const WorldChange& c) {
      return c.kind == WorldChange::Kind::Act && c.party == "rover-a";
    });
    REQUIRE(first != changes.end());
    CHECK(first->tick == 0);
    CHECK_FALSE(first->had_effect);
    ReplayResult replayed;
    CHECK(ticks_apart(run, changes, &replayed).empty());
    CHECK(replayed.refused.empty());
    CHECK(replayed.goal_holds);
    // The scenario's act without effect and the acts the world refused, and no other.
    const auto refused =
        std::count_if(run.messages.begin(), run.messages.end(), [](const Message& m) {
          return m.kind == MessageKind::Event && !read_event(m).refused.empty();
        });
    CHECK(std::count_if(changes.begin(), changes.end(), [](const WorldChange& c) {
            return c.kind == WorldChange::Kind::Act && !c.had_effect;
          }) == 1 + refused);
  }
}

TEST_CASE("replay: a one-monitor team says nothing of effects in observations",
          "[reactive][replay]") {
  const Run run = run_team(Composition::OneMonitor);
  REQUIRE(run.result.goal_reached);
  // The rule of the observation's effect had nothing to go by ...
  for (const Message& m : run.messages)
    if (m.kind == MessageKind::Observation) CHECK_FALSE(read_observation(m).effect);
  // ... so it counted every act, and the replayed world parted from the simulated one.
  std::vector<WorldChange> every_act = world_changes(run.messages);
  for (WorldChange& c : every_act) c.had_effect = true;
  ReplayResult replayed;
  const std::vector<int> apart = ticks_apart(run, every_act, &replayed);
  CHECK_FALSE(apart.empty());
  CHECK_FALSE(replayed.refused.empty());  // rover A's move again, from where it never was
}

TEST_CASE("replay: mars validate --events replays a one-monitor run", "[reactive][replay][cli]") {
  test::TempDir dir;
  const auto run = test::run_mars(
      {"simulate", kDomain, kProblem, "--agents", "rover-a,rover-b,lander-l", "--composition",
       "one-monitor", "--scenario", kScenario, "--events", (dir / "events.jsonl").string()});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto check =
      test::run_mars({"validate", kDomain, kProblem, "--events", (dir / "events.jsonl").string()});
  INFO(check.out << check.err);
  CHECK(check.exit_code == 0);
  const nlohmann::json out = nlohmann::json::parse(check.out);
  CHECK(out["valid"] == true);
  CHECK(out["goal_holds"] == true);
}
