// A team that acts at once: the schedule gives each agent one action at a time, the acts
// of one time can run in any order (checked on the PDDL itself, from the world at that
// time), and a run without failures takes exactly the schedule's makespan in ticks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>

#include "core/file_io.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/control/simulate.h"
#include "reactive/observation/reground.h"
#include "reactive/team/schedule.h"
#include "reactive/transport/bus.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"
#include "validate/execution.h"

using namespace mars;
using namespace mars::reactive;

namespace {

sas::PddlText pddl_of(const std::filesystem::path& domain, const std::filesystem::path& problem) {
  return {domain.string(), problem.string(), read_file(domain.string()),
          read_file(problem.string())};
}

SimulateResult run(const sas::PddlText& pddl, const SimulateOptions& options) {
  InProcessBus transport;
  ResourceLimits limits(std::nullopt, std::nullopt);
  return simulate(pddl, options, transport, limits);
}

// A team benchmark: the PDDL and how its agents are named.
struct TeamProblem {
  std::string name;
  sas::PddlText pddl;
  AgentSpec agents;  // empty: the MA-PDDL :agent types
};

// rovers, satellite, logistics00, depot, transport p01-p06 and the CoDMAP domains p01-p03.
std::vector<TeamProblem> team_problems() {
  std::vector<TeamProblem> out;
  const auto root = test::benchmarks_dir();
  if (!root) return out;
  const std::map<std::string, std::vector<std::string>> types = {
      {"rovers", {"rover"}},
      {"satellite", {"satellite"}},
      {"transport", {"vehicle"}},
      {"logistics00", {"truck", "airplane"}},
      {"depot", {"truck", "hoist"}}};
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    const auto it = types.find(inst.domain_name);
    if (it == types.end() || inst.problem_name > "p06") continue;
    out.push_back({inst.domain_name + "/" + inst.problem_name, pddl_of(inst.domain, inst.problem),
                   AgentSpec{{}, it->second}});
  }
  const auto ma = root->parent_path() / "benchmarks-ma";
  if (std::filesystem::is_directory(ma))
    for (const char* domain : {"rovers", "satellites", "logistics00", "depot"})
      for (const char* problem : {"p01", "p02", "p03"})
        out.push_back(
            {std::string("codmap ") + domain + "/" + problem,
             pddl_of(ma / domain / "domain.pddl", ma / domain / (std::string(problem) + ".pddl")),
             AgentSpec{}});
  return out;
}

// The acts of one time, in the orders to try: every order of up to five, else the plan's,
// the reverse and every order with one pair swapped.
std::vector<std::vector<std::string>> orders_of(std::vector<std::string> acts) {
  std::vector<std::vector<std::string>> out;
  if (acts.size() <= 5) {
    std::sort(acts.begin(), acts.end());
    do out.push_back(acts);
    while (std::next_permutation(acts.begin(), acts.end()));
    return out;
  }
  out.push_back(acts);
  out.emplace_back(acts.rbegin(), acts.rend());
  for (std::size_t i = 0; i < acts.size(); ++i)
    for (std::size_t j = i + 1; j < acts.size(); ++j) {
      std::vector<std::string> swapped = acts;
      std::swap(swapped[i], swapped[j]);
      out.push_back(std::move(swapped));
    }
  return out;
}

// The atoms after `acts` run from the world `atoms` of `pddl`, or nullopt when one cannot run.
std::optional<std::vector<std::string>> after(const sas::PddlText& pddl,
                                              const pddl::ParsedTask& from,
                                              const std::vector<std::string>& acts) {
  validate::Execution world(from.domain, from.problem);
  for (std::size_t k = 0; k < acts.size(); ++k) {
    std::size_t pos = 0;
    const pddl::AtomText atom = pddl::read_atom(acts[k], pos, "action");
    if (world.apply({atom.name, atom.args, 0, 0}, static_cast<int>(k) + 1)) return std::nullopt;
  }
  (void)pddl;
  std::vector<std::string> atoms = world.true_atoms();
  std::sort(atoms.begin(), atoms.end());
  return atoms;
}

}  // namespace

TEST_CASE("the Mars team runs in as many ticks as its schedule's makespan", "[reactive][team]") {
  const auto pddl = pddl_of(test::source_dir() / "domains/mars/domain.pddl",
                            test::source_dir() / "problems/mars/team.pddl");
  SimulateOptions options;
  options.parties.team = {"rover-a", "rover-b", "lander-l"};
  const SimulateResult result = run(pddl, options);
  CHECK(result.goal_reached);
  CHECK(result.failures.empty());
  CHECK(result.makespan == 3);
  CHECK(result.ticks == 3);
  // Rover A samples the rock and sends it (3 actions) while rover B samples the soil and
  // sends it (2): at once, not one after the other.
  CHECK(result.timeline.at("rover-a") == "aaa");
  CHECK(result.timeline.at("rover-b") == "aa.");
  CHECK(result.timeline.at("lander-l") == "...");
  const nlohmann::json summary = result.summary();
  CHECK(summary["per_agent"]["rover-a"]["busy_ticks"] == 3);
  CHECK(summary["per_agent"]["rover-b"]["idle_ticks"] == 1);
}

TEST_CASE("rovers p07: the schedule never gives a rover two actions at one time",
          "[reactive][team][benchmarks]") {
  const auto root = test::benchmarks_dir();
  if (!root) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const auto planned = test::plan_pddl(*root / "rovers/domain.pddl", *root / "rovers/p07.pddl", 30);
  REQUIRE(planned);
  const Team team =
      make_team(planned->task, resolve_agents({{}, {"rover"}}, planned->pddl, planned->task));
  const std::vector<int>& plan = planned->plan.operators;
  const auto double_booked = [&](const Schedule& schedule) {
    std::map<std::pair<int, int>, int> per_agent_time;
    int most = 0;
    for (std::size_t i = 0; i < plan.size(); ++i)
      most = std::max(most, ++per_agent_time[{team.owner[plan[i]], schedule.time[i]}]);
    return most > 1;
  };
  // Interference alone lets one rover calibrate and sample at one time ...
  CHECK(double_booked(schedule_plan(planned->task, plan)));
  // ... an agent as a unary resource does not.
  const Schedule schedule = schedule_plan(planned->task, plan, team.owner);
  CHECK_FALSE(double_booked(schedule));
  // Each step's waits are steps of other agents that come before it.
  for (std::size_t i = 0; i < plan.size(); ++i)
    for (int j : schedule.waits[i]) {
      CHECK(team.owner[plan[j]] != team.owner[plan[i]]);
      CHECK(schedule.time[j] < schedule.time[i]);
    }
}

TEST_CASE("every benchmark team plan runs as parallel ticks, the acts of a tick in any order",
          "[reactive][team][benchmarks]") {
  const std::vector<TeamProblem> problems = team_problems();
  if (problems.empty()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int checked = 0, parallel_ticks = 0;
  for (const TeamProblem& p : problems) {
    INFO(p.name);
    const auto planned = test::plan_pddl(p.pddl.domain_file, p.pddl.problem_file, 20);
    if (!planned) continue;
    const Team team =
        make_team(planned->task, resolve_agents(p.agents, planned->pddl, planned->task));
    const std::vector<int>& plan = planned->plan.operators;
    const Schedule schedule = schedule_plan(planned->task, plan, team.owner);
    std::vector<std::vector<std::string>> ticks(schedule.makespan);
    for (std::size_t i = 0; i < plan.size(); ++i)
      ticks[schedule.time[i]].push_back(
          planner::pddl_action(planned->task.operators[plan[i]].name));
    pddl::ParsedTask world = pddl::load_task_text(p.pddl.domain, p.pddl.domain_file, p.pddl.problem,
                                                  p.pddl.problem_file);
    for (int t = 0; t < schedule.makespan; ++t) {
      INFO("tick " << t);
      REQUIRE_FALSE(ticks[t].empty());
      if (ticks[t].size() > 1) ++parallel_ticks;
      std::optional<std::vector<std::string>> first;
      for (const std::vector<std::string>& order : orders_of(ticks[t])) {
        const auto atoms = after(p.pddl, world, order);
        REQUIRE(atoms);  // every act can run, whatever the order
        if (!first) first = atoms;
        CHECK(*atoms == *first);  // and they all leave the same world
      }
      world = pddl::load_task_text(p.pddl.domain, p.pddl.domain_file,
                                   problem_from_state(p.pddl, *first), "the world after a tick");
    }
    validate::Execution end(world.domain, world.problem);
    CHECK(end.goal_holds());
    ++checked;
  }
  CHECK(checked >= 30);
  CHECK(parallel_ticks > 0);
}

TEST_CASE("without failures a benchmark team takes as many ticks as its makespan",
          "[reactive][team][benchmarks]") {
  const std::vector<TeamProblem> problems = team_problems();
  if (problems.empty()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int checked = 0;
  for (const TeamProblem& p : problems) {
    INFO(p.name);
    const auto planned = test::plan_pddl(p.pddl.domain_file, p.pddl.problem_file, 20);
    if (!planned) continue;
    SimulateOptions options;
    options.parties.team = resolve_agents(p.agents, planned->pddl, planned->task);
    options.parties.strategy = Strategy::Replan;  // no failure: no T' is needed
    const SimulateResult result = run(p.pddl, options);
    CHECK(result.goal_reached);
    CHECK(result.failures.empty());
    CHECK(result.ticks == result.makespan);
    CHECK(result.makespan <= static_cast<int>(planned->plan.operators.size()));
    ++checked;
  }
  CHECK(checked >= 30);
}
