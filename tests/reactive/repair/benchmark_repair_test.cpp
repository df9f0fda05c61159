// Repairs on benchmark plans: for seeded random perturbations of plan states, every
// recovery that repair returns, followed by the rest of the plan, reaches the goal from the
// observed state (executed on the task); states outside T' (two variables changed) go
// through the online search.
#include <catch2/catch.hpp>
#include <random>

#include "planner/plan_file.h"
#include "reactive/execution/replanning.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/transition_system.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

bool reaches_goal(const TransitionSystem& ts, std::vector<int> state, const RepairAnswer& a) {
  // The recovery, then the plan's steps the answer says still run (not always a suffix: a
  // state that shows later steps done is measured against the steps left).
  std::vector<int> ops = a.recovery;
  for (int i : a.rest_steps) ops.push_back(ts.plan.operators[i]);
  for (int op : ops) {
    if (!planner::is_applicable(ts.task(), state, op)) return false;
    state = planner::successor(ts.task(), state, op);
  }
  return planner::satisfies_goal(ts.task(), state);
}

}  // namespace

TEST_CASE("recoveries on benchmark plans reach the goal", "[reactive][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const std::vector<std::string> domains = {"rovers", "logistics00", "depot", "satellite"};
  int tried = 0, in_ts = 0, online = 0, replanned = 0, help = 0;
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    if (std::find(domains.begin(), domains.end(), inst.domain_name) == domains.end()) continue;
    if (inst.problem_name != "p01" && inst.problem_name != "p02") continue;
    test::TempDir dir;
    const std::string plan_path = (dir / "plan.json").string();
    const auto planned = test::run_mars({"plan", inst.domain.string(), inst.problem.string(), "-o",
                                         plan_path, "--time-limit", "60s"});
    INFO(inst.domain_name << "/" << inst.problem_name << ": " << planned.err);
    REQUIRE(planned.exit_code == 0);
    const planner::PlanFile plan = planner::read_plan_file(plan_path);
    ExtendOptions options;
    options.seed_budget = 500;
    const TransitionSystem ts = extend(plan.task, plan.plan, options);
    const RepairContext ctx(ts);
    std::mt19937 rng(20261213);
    const int n = ts.plan_length();
    if (n == 0) continue;
    for (int k = 0; k < 30; ++k) {
      const int changes = 1 + k % 2;
      const int i = static_cast<int>(rng() % n);
      RepairQuery query;
      query.observation = observation_of_state(ts.state(ts.plan_state_ids[i]));
      const sas::Operator& op = ts.task().operators[ts.plan.operators[i]];
      for (int c = 0; c < changes; ++c) {
        // The first change on a precondition variable of a_{i+1} (the paper's exogenous
        // events), the second anywhere.
        const int var = c == 0 && !op.preconditions.empty()
                            ? op.preconditions[rng() % op.preconditions.size()].var
                            : static_cast<int>(rng() % ts.task().num_variables());
        const int size = ts.task().variables[var].domain_size();
        if (size < 2) continue;
        query.observation.state[var] =
            (query.observation.state[var] + 1 + static_cast<int>(rng() % (size - 1))) % size;
      }
      query.online_budget = 5000;
      // Sometimes the planning agent takes over.
      const RepairAnswer a = k % 5 == 0 ? repair_then_replan(ctx, query) : repair(ctx, query);
      ++tried;
      INFO("step " << i << ", status " << status_name(a.status));
      switch (a.status) {
        case RepairStatus::NeedsHelp:
        case RepairStatus::NoHelper:
        case RepairStatus::Unsolvable:  // the replan proved a changed state a dead end
          ++help;
          continue;
        case RepairStatus::NeedsReplan:
          FAIL("a SAS+ state is never outside the task");
          break;
        case RepairStatus::Repaired:
          ++in_ts;
          break;
        case RepairStatus::RepairedOnline:
          ++online;
          break;
        case RepairStatus::Replanned:
          ++replanned;
          break;
        case RepairStatus::OnPlan:
          break;
      }
      CHECK(reaches_goal(ts, query.observation.state, a));
      // Not in T': answered online, by replanning, or (status repaired) by the stored
      // recovery of a T' state nearby, run from here; a state of T' by its own.
      if (ts.find(query.observation.state) < 0 && a.status == RepairStatus::Repaired)
        CHECK(a.adapted_from >= 0);
      if (ts.find(query.observation.state) >= 0) CHECK(a.adapted_from == -1);
    }
  }
  WARN("benchmark repairs: " << tried << " tried, " << in_ts << " from T', " << online
                             << " online, " << replanned << " replanned, " << help
                             << " needs help or unsolvable");
  CHECK(tried > 0);
  CHECK(in_ts > 0);
  CHECK(online > 0);
}
