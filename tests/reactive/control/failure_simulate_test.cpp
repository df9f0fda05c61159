// The simulated world of `mars simulate`: from a failure model (its events and no-effect
// draws) and from the variable-level random model, every world a run makes keeps the
// task's mutex groups, as its events log replayed apart from the simulator shows.
#include <catch2/catch.hpp>

#include "core/file_io.h"
#include "reactive/control/simulate.h"
#include "reactive/failures/ground_model.h"
#include "reactive/failures/mutex_groups.h"
#include "reactive/transport/bus.h"
#include "tests/reactive/world_replay.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::filesystem::path mars_file(const std::string& name) { return test::source_dir() / name; }

sas::PddlText pddl_of(const std::filesystem::path& domain, const std::filesystem::path& problem) {
  return {domain.string(), problem.string(), read_file(domain.string()),
          read_file(problem.string())};
}

struct Run {
  SimulateResult result;
  test::ReplayReport replay;
};

Run run(const sas::PddlText& pddl, const SimulateOptions& options) {
  std::vector<Message> log;
  InProcessBus bus([&](const Message& m) { log.push_back(m); });
  ResourceLimits limits(std::nullopt, std::nullopt);
  Run out;
  out.result = simulate(pddl, options, bus, limits);
  out.replay = test::replay_log(pddl, log);
  return out;
}

SimulateOptions with_model(const sas::PddlText& pddl, const std::filesystem::path& model,
                           std::uint64_t seed, const std::vector<std::string>& team = {}) {
  ResourceLimits limits(std::nullopt, std::nullopt);
  SimulateOptions options;
  options.parties.team = team;
  options.max_ticks = 200;
  options.random.seed = seed;
  options.random.model =
      std::make_shared<const FailureModel>(load_failure_model(model.string(), pddl, limits));
  options.parties.extend.failures = options.random.model;
  return options;
}

// Runs `seeds` seeds; checks each replay and returns how many failures T' answered, of how many.
std::pair<int, int> check_runs(const sas::PddlText& pddl, const std::filesystem::path& model,
                               int seeds, const std::vector<std::string>& team = {}) {
  int model_events = 0, failures = 0, by_tprime = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    INFO("seed " << seed);
    const Run r = run(pddl, with_model(pddl, model, seed, team));
    CHECK(r.replay.violations.empty());
    CHECK(r.replay.refused.empty());
    CHECK(r.replay.goal == r.result.goal_reached);
    model_events += r.replay.model_events;
    // Of the failures a retry does not fix: how many T' answers.
    for (const FailureRecord& f : r.result.failures) {
      if (f.fixed_by == FixedBy::Retry) continue;
      ++failures;
      by_tprime += f.fixed_by == FixedBy::TPrime;
    }
  }
  CHECK(model_events > 0);
  return {by_tprime, failures};
}

}  // namespace

TEST_CASE("a failure model's world: the Mars example and team, worlds the domain allows",
          "[reactive][failures][simulate]") {
  const auto domain = mars_file("domains/mars/domain.pddl");
  const auto model = mars_file("domains/mars/failures.json");
  const auto [alone, alone_failures] =
      check_runs(pddl_of(domain, mars_file("problems/mars/paper.pddl")), model, 12);
  const auto [team, team_failures] =
      check_runs(pddl_of(domain, mars_file("problems/mars/team.pddl")), model, 6,
                 {"rover-a", "rover-b", "lander-l"});
  // The model's failures happen, and T' answers most of those a retry does not fix.
  CHECK(alone_failures + team_failures > 0);
  CHECK(alone + team > (alone_failures + team_failures) / 2);
}

TEST_CASE("a failure model's world: the same seed gives the same events",
          "[reactive][failures][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  const std::vector<std::string> team = {"rover-a", "rover-b", "lander-l"};
  auto events_of = [&](std::uint64_t seed) {
    std::string text;
    InProcessBus bus([&](const Message& m) {
      nlohmann::json j = m.to_json();
      j["body"].erase("time");
      text += j.dump() + "\n";
    });
    ResourceLimits limits(std::nullopt, std::nullopt);
    simulate(pddl, with_model(pddl, mars_file("domains/mars/failures.json"), seed, team), bus,
             limits);
    return text;
  };
  // The first seeds whose runs have events of the model: each run again gives its log.
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> logs;
  for (std::uint64_t seed = 1; seed <= 40 && seeds.size() < 2; ++seed) {
    const std::string log = events_of(seed);
    if (log.find("\"cause\":\"event (") == std::string::npos) continue;
    seeds.push_back(seed);
    logs.push_back(log);
  }
  REQUIRE(seeds.size() == 2);
  for (std::size_t k = 0; k < seeds.size(); ++k) CHECK(events_of(seeds[k]) == logs[k]);
  CHECK(logs[0] != logs[1]);
}

// What each party reports of its T's, checked against the summary's totals; returns how
// many parties built a T' again and how many of those reused the model's grounding.
static std::pair<int, int> check_tprime_cost(const SimulateResult& result, std::size_t parties) {
  const nlohmann::json s = result.summary();
  const double preparation = s.at("preparation_cpu_s").get<double>();
  const double rebuild = s.at("rebuild_cpu_s").get<double>();
  CHECK(preparation > 0);  // every party built a T' on the first plan
  CHECK(rebuild >= 0);
  CHECK(s.at("cpu_total_s").get<double>() ==
        Approx(preparation + rebuild + s.at("deliberation_cpu_total_s").get<double>()));
  REQUIRE(result.agents.size() == parties);
  int rebuilt = 0, reused = 0;
  for (const auto& [name, report] : result.agents) {
    INFO(name);
    const int builds = static_cast<int>(report.at("tprime_builds"));
    const int groundings = static_cast<int>(report.at("model_groundings"));
    CHECK(builds >= 1);
    CHECK(report.at("prepare_cpu_s") > 0);
    CHECK(groundings >= 1);
    CHECK(groundings <= builds);
    if (builds > 1) {
      ++rebuilt;
      CHECK(report.at("rebuild_cpu_s") > 0);
      reused += groundings < builds;
    }
  }
  return {rebuilt, reused};
}

TEST_CASE("simulate's summary counts the CPU of T' (first builds, rebuilds) beside deliberation",
          "[reactive][failures][simulate]") {
  const auto pddl =
      pddl_of(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/team.pddl"));
  const auto model = mars_file("domains/mars/failures.json");
  const std::vector<std::string> team = {"rover-a", "rover-b", "lander-l"};
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    INFO("seed " << seed);
    check_tprime_cost(run(pddl, with_model(pddl, model, seed, team)).result, team.size());
  }
  // Replanning builds no T'.
  SimulateOptions replan = with_model(pddl, model, 1, team);
  replan.parties.strategy = Strategy::Replan;
  const nlohmann::json s = run(pddl, replan).result.summary();
  CHECK(s.at("preparation_cpu_s").get<double>() == 0);
  CHECK(
      s.at("cpu_total_s").get<double>() ==
      Approx(s.at("rebuild_cpu_s").get<double>() + s.at("deliberation_cpu_total_s").get<double>()));
}

TEST_CASE("a party grounds the failure model once for the T's of plans on the same problem",
          "[reactive][failures][simulate][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const auto model = mars_file("domains/rovers/failures.json");
  int rebuilt = 0, reused = 0;
  const std::vector<std::pair<std::string, std::vector<std::string>>> problems = {
      {"p01", {"rover0"}}, {"p03", {"rover0", "rover1"}}};
  for (const auto& [problem, team] : problems) {
    const auto pddl = pddl_of(*benchmarks / "rovers" / "domain.pddl",
                              *benchmarks / "rovers" / (problem + ".pddl"));
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO(problem << " seed " << seed);
      const Run r = run(pddl, with_model(pddl, model, seed, team));
      CHECK(r.replay.violations.empty());
      const auto [b, u] = check_tprime_cost(r.result, team.size());
      rebuilt += b;
      reused += u;
    }
  }
  // Recoveries made new plans on the problem's PDDL: the T's built again took the model
  // grounded for the first.
  CHECK(rebuilt > 0);
  CHECK(reused == rebuilt);
}

TEST_CASE("a failure model's world on benchmark domains keeps their mutex groups",
          "[reactive][failures][simulate][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const char* name : {"logistics00", "rovers", "satellite", "depot"}) {
    INFO(name);
    const auto pddl = pddl_of(*benchmarks / name / "domain.pddl", *benchmarks / name / "p01.pddl");
    check_runs(pddl, mars_file(std::string("domains/") + name + "/failures.json"), 6);
  }
}

TEST_CASE("the variable-level random model never breaks a mutex group",
          "[reactive][failures][simulate][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // Gripper: a ball carried by a gripper that is also free, were a ball's variable changed
  // alone; logistics: a package's variable alone can change freely.
  for (const char* name : {"gripper", "logistics00"}) {
    const auto pddl = pddl_of(*benchmarks / name / "domain.pddl", *benchmarks / name / "p01.pddl");
    int events = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      INFO(name << " seed " << seed);
      SimulateOptions options;
      options.max_ticks = 200;
      options.random = {0.1, 0.5, seed, nullptr};
      const Run r = run(pddl, options);
      CHECK(r.replay.violations.empty());
      events += r.replay.events;
    }
    CHECK(events > 0);
  }
}

TEST_CASE("a change of one variable keeps the mutex groups only when it moves a token",
          "[reactive][failures]") {
  // A gripper's variable {free g, none}, a ball's {at b room, carry b g}, tied by the group
  // {free g, carry b g}; a rover's position {at r w1, at r w2}; a path that can close.
  sas::Task task;
  task.variables = {{"var0", -1, {"Atom free(g)", "<none of those>"}},
                    {"var1", -1, {"Atom at(b, room)", "Atom carry(b, g)"}},
                    {"var2", -1, {"Atom at(r, w1)", "Atom at(r, w2)"}},
                    {"var3", -1, {"Atom path(w1, w2)", "NegatedAtom path(w1, w2)"}}};
  task.mutex_groups = {{{{0, 0}, {1, 1}}}, {{{1, 0}, {1, 1}}}, {{{2, 0}, {2, 1}}}, {{{3, 0}}}};
  const std::vector<int> state = {0, 0, 0, 0};
  task.initial_state = state;
  // The ball picked up by a gripper that stays free: two atoms of one group.
  CHECK_FALSE(keeps_mutex_groups(task, state, 1, 1));
  // The gripper taken while it carries nothing: a group that held one atom holds none.
  CHECK_FALSE(keeps_mutex_groups(task, state, 0, 1));
  // The ball dropped by a gripper that stays taken: likewise.
  CHECK_FALSE(keeps_mutex_groups(task, {1, 1, 0, 0}, 1, 0));
  // The rover elsewhere, the path closed: the domain's own kind of change.
  CHECK(keeps_mutex_groups(task, state, 2, 1));
  CHECK(keeps_mutex_groups(task, state, 3, 1));
}
