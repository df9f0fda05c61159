// Repair that holds in the world: observed states as users give them (whole problem
// files, road maps with a road missing, static atoms named false, a rock that vanished),
// answered from T' or by grounding again, and every answer executed on the PDDL itself
// from a problem whose :init is the observed state.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <sstream>

#include "core/file_io.h"
#include "reactive/execution/replanning.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::filesystem::path world_file(const std::string& name) {
  return test::source_dir() / "tests" / "data" / "world" / name;
}

std::filesystem::path mars_file(const std::string& name) { return test::source_dir() / name; }

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// The atoms of a problem file's :init, as a user would paste it.
ObservedAtoms problem_atoms(const std::filesystem::path& problem) {
  return atoms_from_pddl(read_file(problem.string()), problem.string());
}

// The static atoms of the problem (true in its :init) whose predicate is `predicate`.
std::vector<std::string> static_atoms_of(const sas::Task& task, const std::string& predicate) {
  std::vector<std::string> out;
  for (const std::string& a : task.static_atoms)
    if (a.rfind("(" + predicate + " ", 0) == 0) out.push_back(a);
  return out;
}

}  // namespace

TEST_CASE("each benchmark problem file, given as the observed state, is s_0 of its own T'",
          "[reactive][world][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int checked = 0, shortcuts = 0, unplanned = 0;
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    INFO(inst.domain_name << "/" << inst.problem_name);
    const auto planned = test::plan_pddl(inst.domain, inst.problem, 3);
    if (!planned) {
      ++unplanned;
      continue;
    }
    // The plan's states and its static events are enough here (the T' task then has the
    // static atoms as variables, read by the same rule).
    ExtendOptions options;
    options.seed_budget = 0;
    options.first_situation = false;
    options.exogenous_predicates = planned->task.static_predicates;
    options.exogenous = !options.exogenous_predicates.empty();
    const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
    const RepairContext ctx(ts);
    RepairQuery query;
    query.observation = ctx.observations().read(problem_atoms(inst.problem), inst.problem.string());
    REQUIRE_FALSE(query.observation.outside());
    CHECK(query.observation.false_static.empty());
    CHECK(query.observation.assumed_predicates.empty());  // the file lists every static atom
    CHECK(query.observation.state == ts.task().initial_state);
    const RepairAnswer a = repair(ctx, query);
    CHECK(a.state_id == ts.plan_state_ids[0]);
    ++checked;
    if (a.status == RepairStatus::OnPlan) {
      CHECK(a.resume_step >= 0);
      continue;
    }
    // The cheapest answer T' holds: the plan's own detours cut out (visitall plans revisit).
    REQUIRE(a.status == RepairStatus::Repaired);
    CHECK(a.recovery_cost + ts.suffix_cost[a.resume_step] < ts.plan.cost);
    const auto report = test::check_in_world(ts, query.observation, a);
    INFO(report.to_text());
    CHECK(report.valid);
    ++shortcuts;
  }
  WARN(checked << " problem files answered at s_0 (" << shortcuts
               << " by a shortcut through the plan's own states); " << unplanned
               << " not planned within 3 s");
  CHECK(checked >= 110);
}

TEST_CASE("a road map without one road: the recovery avoids it and holds in the world",
          "[reactive][world]") {
  const auto planned =
      test::plan_pddl(world_file("roads-domain.pddl"), world_file("roads-p01.pddl"));
  REQUIRE(planned);
  const TransitionSystem ts = extend(planned->task, planned->plan, ExtendOptions{}, planned->pddl);
  const RepairContext ctx(ts);
  const std::vector<std::string> links = static_atoms_of(planned->task, "link");
  REQUIRE(links.size() == 10);
  int repaired = 0;
  for (int i = 0; i < ts.plan_length(); ++i) {
    const std::string action = planner::pddl_action(ts.task().operators[ts.plan.operators[i]].name);
    if (action.rfind("(drive ", 0) != 0) continue;
    // (drive truck1 s0 s1 driver1) uses (link s0 s1)
    std::istringstream words(action.substr(1, action.size() - 2));
    std::string verb, truck, from, to;
    words >> verb >> truck >> from >> to;
    const std::string closed = "(link " + from + " " + to + ")";
    std::vector<std::string> atoms =
        test::fluent_atoms(planned->task, ts.state(ts.plan_state_ids[i]));
    for (const std::string& l : links)
      if (l != closed) atoms.push_back(l);  // the map as the user sees it, one road missing
    INFO("step " << i << ": " << closed << " closed");
    RepairQuery query;
    query.observation = ctx.observations().read(test::observed(atoms), "state.json");
    CHECK(query.observation.false_static == std::vector<std::string>{closed});
    // Types were not listed: assumed as in the problem, and said so.
    CHECK(contains(query.observation.assumed_predicates, "truck"));
    CHECK_FALSE(contains(query.observation.assumed_predicates, "link"));
    const RepairAnswer a = repair(ctx, query);
    INFO(status_name(a.status) << " " << a.reason);
    REQUIRE((a.status == RepairStatus::Repaired || a.status == RepairStatus::RepairedOnline));
    for (const std::string& r : test::recovery_actions(ts, a))
      CHECK(r.rfind("(drive " + truck + " " + from + " " + to + " ", 0) != 0);
    const auto report = test::check_in_world(ts, query.observation, a);
    INFO(report.to_text());
    CHECK(report.valid);
    ++repaired;
  }
  CHECK(repaired >= 3);
}

TEST_CASE("the observation rule for static predicates", "[reactive][world]") {
  const auto planned =
      test::plan_pddl(world_file("roads-domain.pddl"), world_file("roads-p01.pddl"));
  REQUIRE(planned);
  const TransitionSystem ts = extend(planned->task, planned->plan, ExtendOptions{}, planned->pddl);
  const RepairContext ctx(ts);
  const std::vector<std::string> s0 = test::fluent_atoms(ts.task(), ts.task().initial_state);

  SECTION("listing none of a predicate's atoms leaves them as in the problem") {
    const Observation o = ctx.observations().read(test::observed(s0), "s.json");
    CHECK(o.false_static.empty());
    CHECK(contains(o.assumed_predicates, "link"));
    CHECK(o.state == ts.task().initial_state);
  }
  SECTION("listing some lists all: the others are false and their operators disabled") {
    std::vector<std::string> atoms = s0;
    atoms.push_back("(truck truck1)");  // trucks listed, drivers not
    atoms.push_back("(link s0 s1)");
    const Observation o = ctx.observations().read(test::observed(atoms), "s.json");
    CHECK(contains(o.false_static, "(link s1 s2)"));
    CHECK_FALSE(contains(o.false_static, "(truck truck1)"));
    CHECK(contains(o.assumed_predicates, "driver"));
    const std::vector<char> disabled = disabled_operators(ts.task(), o);
    for (int op = 0; op < ts.task().num_operators(); ++op)
      if (ts.task().operators[op].name == "drive truck1 s1 s2 driver1") CHECK(disabled[op]);
  }
  SECTION("an atom under \"false\" is false, the rest of its predicate as in the problem") {
    const Observation o = ctx.observations().read(test::observed(s0, {"(link s2 s0)"}), "s.json");
    CHECK(o.false_static == std::vector<std::string>{"(link s2 s0)"});
    CHECK(contains(o.assumed_predicates, "link"));
  }
  SECTION("atoms of irrelevant variables are ignored and reported") {
    std::vector<std::string> atoms = s0;
    atoms.push_back("(at package2 s1)");
    const Observation o = ctx.observations().read(test::observed(atoms), "s.json");
    CHECK_FALSE(o.outside());
    CHECK(o.ignored == std::vector<std::string>{"(at package2 s1)"});
  }
  SECTION("unknown predicates and objects are bad input") {
    std::vector<std::string> atoms = s0;
    atoms.push_back("(at truck1 s9)");
    CHECK_THROWS_WITH(ctx.observations().read(test::observed(atoms), "s.json"),
                      Catch::Contains("unknown object 's9'"));
    atoms.back() = "(parked truck1)";
    CHECK_THROWS_WITH(ctx.observations().read(test::observed(atoms), "s.json"),
                      Catch::Contains("unknown predicate 'parked'"));
  }
}

TEST_CASE("rovers: can_traverse of the next move false is repaired from T' by a detour",
          "[reactive][world][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int from_ts = 0, moves = 0, impossible = 0;
  for (const char* problem : {"p01", "p02", "p03", "p04", "p05", "p06"}) {
    const auto root = *test::benchmarks_dir() / "rovers";
    const auto planned =
        test::plan_pddl(root / "domain.pddl", root / (std::string(problem) + ".pddl"));
    REQUIRE(planned);
    const TransitionSystem ts =
        extend(planned->task, planned->plan, ExtendOptions{}, planned->pddl);
    const RepairContext ctx(ts);
    for (int i = 0; i < ts.plan_length(); ++i) {
      const std::string action =
          planner::pddl_action(ts.task().operators[ts.plan.operators[i]].name);
      if (action.rfind("(navigate ", 0) != 0) continue;
      ++moves;
      const std::string traverse = "(can_traverse " + action.substr(10);
      RepairQuery query;
      query.observation = ctx.observations().read(
          test::observed(test::fluent_atoms(ts.task(), ts.state(ts.plan_state_ids[i])), {traverse}),
          "state.json");
      INFO(problem << " step " << i << ": " << traverse << " false");
      CHECK(contains(query.observation.false_static, traverse));
      const RepairAnswer a = repair(ctx, query);
      INFO(status_name(a.status) << " " << a.reason);
      CHECK(a.state_id >= 0);  // the static event is a state of T'
      if (a.status == RepairStatus::NeedsHelp && !a.budget_hit) {
        ++impossible;  // the online search exhausted the rover's space: no other way there
        continue;
      }
      CHECK(a.status == RepairStatus::Repaired);
      if (a.status == RepairStatus::Repaired) ++from_ts;
      CHECK_FALSE(contains(test::recovery_actions(ts, a), action));
      const auto report = test::check_in_world(ts, query.observation, a);
      INFO(report.to_text());
      CHECK(report.valid);
    }
  }
  WARN(from_ts << " of " << moves << " blocked traverses repaired from T' (" << impossible
               << " have no other way)");
  CHECK(from_ts == moves - impossible);
  CHECK(from_ts >= 2);  // IPC rovers maps are mostly trees: few traverses have a detour
}

TEST_CASE("a vanished rock is outside the task: needs-replan, and --replan grounds again",
          "[reactive][world]") {
  const auto problem = mars_file("problems/mars/p01.pddl");
  const auto planned = test::plan_pddl(mars_file("domains/mars/domain.pddl"), problem);
  REQUIRE(planned);
  const TransitionSystem ts = extend(planned->task, planned->plan, ExtendOptions{}, planned->pddl);
  const RepairContext ctx(ts);
  ObservedAtoms atoms = problem_atoms(problem);
  std::erase_if(atoms.true_atoms, [](const GivenAtom& a) { return a.text == "(rock-at w3)"; });
  RepairQuery query;
  query.observation = ctx.observations().read(atoms, problem.string());
  REQUIRE(query.observation.outside());
  CHECK_THAT(query.observation.inexpressible[0], Catch::Contains("(rock-at w3)"));
  RepairAnswer a = repair(ctx, query);
  CHECK(a.status == RepairStatus::NeedsReplan);
  CHECK_THAT(a.reason, Catch::Contains("outside the task"));

  a = repair_then_replan(ctx, query);
  REQUIRE(a.status == RepairStatus::Replanned);
  CHECK_FALSE(a.replan_actions.empty());
  const auto report = test::check_in_world(ts, query.observation, a);
  INFO(report.to_text());
  CHECK(report.valid);
}

TEST_CASE("a truck where no road leads is outside the task, not bad input", "[reactive][world]") {
  const auto planned =
      test::plan_pddl(world_file("roads-domain.pddl"), world_file("roads-p01.pddl"));
  REQUIRE(planned);
  const TransitionSystem ts = extend(planned->task, planned->plan, ExtendOptions{}, planned->pddl);
  const RepairContext ctx(ts);
  std::vector<std::string> atoms = test::fluent_atoms(ts.task(), ts.task().initial_state);
  std::replace(atoms.begin(), atoms.end(), std::string("(at truck1 s0)"),
               std::string("(at truck1 s4)"));
  RepairQuery query;
  query.observation = ctx.observations().read(test::observed(atoms), "s.json");
  REQUIRE(query.observation.outside());
  CHECK_THAT(query.observation.inexpressible[0], Catch::Contains("(at truck1 s4)"));
  const RepairAnswer a = repair_then_replan(ctx, query);
  // Grounded again, the goal (at truck1 s0) cannot be reached from s4: said, not crashed;
  // a T' of no single agent has nobody to ask, so that proof is the answer.
  CHECK(a.status == RepairStatus::Unsolvable);
  CHECK_THAT(a.reason, Catch::Contains("grounded again"));
}

TEST_CASE("failed step: the recovery never contains a_N and rejoins at N or later",
          "[reactive][world]") {
  int checked = 0, found = 0;
  for (const char* p : {"p01", "p02", "p03"}) {
    const auto planned = test::plan_pddl(mars_file("domains/mars/domain.pddl"),
                                         mars_file(std::string("problems/mars/") + p + ".pddl"));
    REQUIRE(planned);
    ExtendOptions options;
    options.agent = "rover-a";
    const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
    const RepairContext ctx(ts);
    for (int step = 1; step <= ts.plan_length(); ++step) {
      const int failed_op = ts.plan.operators[step - 1];
      if (ts.task().operators[failed_op].name.find("rover-a") == std::string::npos) continue;
      RepairQuery query;
      query.observation = ctx.observations().read(
          test::observed(test::fluent_atoms(ts.task(), ts.state(ts.plan_state_ids[step - 1]))),
          "state.json");
      query.failed_step = step;
      const RepairAnswer a = repair(ctx, query);
      ++checked;
      INFO(p << " step " << step << ": " << status_name(a.status) << " " << a.reason);
      if (a.status == RepairStatus::NeedsHelp || a.status == RepairStatus::NoHelper) {
        CHECK_THAT(a.reason, Catch::Contains("--failed-step"));
        continue;
      }
      ++found;
      CHECK(a.resume_step >= step);
      CHECK(std::find(a.recovery.begin(), a.recovery.end(), failed_op) == a.recovery.end());
      const auto report = test::check_in_world(ts, query.observation, a);
      INFO(report.to_text());
      CHECK(report.valid);
    }
  }
  WARN("--failed-step: " << found << " of " << checked << " steps recovered without a_N");
  CHECK(found > 0);
}

TEST_CASE("agent: recoveries and replans use only the agent's actions", "[reactive][world]") {
  const auto planned =
      test::plan_pddl(mars_file("domains/mars/domain.pddl"), mars_file("problems/mars/p03.pddl"));
  REQUIRE(planned);
  ExtendOptions options;
  options.agent = "rover-a";
  const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
  const RepairContext ctx(ts);
  std::mt19937 rng(816);
  int answered = 0;
  for (int k = 0; k < 60; ++k) {
    const int i = static_cast<int>(rng() % (ts.plan_length() + 1));
    std::vector<int> state = ts.state(ts.plan_state_ids[i]);
    const int var = static_cast<int>(rng() % planned->task.num_variables());
    const int size = ts.task().variables[var].domain_size();
    state[var] = (state[var] + 1 + static_cast<int>(rng() % (size - 1))) % size;
    RepairQuery query;
    query.observation = observation_of_state(state);
    query.online_budget = 3000;
    const RepairAnswer a = k % 2 == 0 ? repair_then_replan(ctx, query) : repair(ctx, query);
    if (a.status == RepairStatus::NeedsHelp) {
      for (const HelpNeeded& h : a.help) CHECK(h.action.find("rover-a") == std::string::npos);
      continue;
    }
    ++answered;
    for (const std::string& action : test::recovery_actions(ts, a)) {
      INFO(status_name(a.status) << ": " << action);
      CHECK(action.find("rover-a") != std::string::npos);
    }
  }
  CHECK(answered > 0);
}

TEST_CASE("on states of T', the answer's cost is the cheapest path T' holds", "[reactive][world]") {
  for (const char* p : {"p01", "p03"}) {
    const auto planned = test::plan_pddl(mars_file("domains/mars/domain.pddl"),
                                         mars_file(std::string("problems/mars/") + p + ".pddl"));
    REQUIRE(planned);
    ExtendOptions options;
    options.prune_unrecoverable = false;
    const TransitionSystem ts = extend(planned->task, planned->plan, options, planned->pddl);
    const RepairContext ctx(ts);
    const int n = ts.plan_length();
    // Exhaustive reference: from a state, the cheapest of g(reached) + suffix(j) over every
    // reached state satisfying K_j, optionally without one operator.
    auto reference = [&](int start, int banned_op, int lo) {
      std::vector<long long> g(ts.num_states(), -1);
      g[start] = 0;
      bool changed = true;
      while (changed) {  // Bellman-Ford: T' is small, and it shares no code with repair
        changed = false;
        ts.for_each_transition([&](int from, int to, int op) {
          if (g[from] < 0 || op == banned_op) return;
          const long long via = g[from] + ts.task().operators[op].cost;
          if (g[to] < 0 || via < g[to]) {
            g[to] = via;
            changed = true;
          }
        });
      }
      long long best = -1;
      for (int s = 0; s < ts.num_states(); ++s) {
        if (g[s] < 0) continue;
        for (int j = lo; j <= n; ++j)
          if (satisfies(ts.state(s), ts.kernels[j]) &&
              (best < 0 || g[s] + ts.suffix_cost[j] < best))
            best = g[s] + ts.suffix_cost[j];
      }
      return best;
    };
    std::mt19937 rng(77);
    for (int k = 0; k < 40; ++k) {
      const int id = static_cast<int>(rng() % ts.num_states());
      RepairQuery query;
      query.observation = observation_of_state(ts.state(id));
      query.online_budget = 0;  // T' only
      const bool failed = k % 2 == 1 && ts.step[id] < n;
      int banned = -1, lo = 0;
      if (failed) {
        query.failed_step = ts.step[id] + 1;
        banned = ts.plan.operators[ts.step[id]];
        lo = ts.step[id] + 1;
      }
      const long long expected = reference(id, banned, lo);
      const RepairAnswer a = repair(ctx, query);
      INFO(p << " state " << id << (failed ? " with --failed-step" : "") << ": "
             << status_name(a.status));
      if (expected < 0) {
        CHECK(a.status == RepairStatus::NeedsHelp);
        continue;
      }
      REQUIRE(a.resume_step >= 0);
      CHECK(a.recovery_cost + ts.suffix_cost[a.resume_step] == expected);
    }
  }
}
