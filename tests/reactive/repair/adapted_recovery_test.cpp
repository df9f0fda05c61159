// A failure state T' does not hold exactly, because something neither the recovery nor the
// rest of the plan looks at has changed as well (another agent went elsewhere, a sample no
// goal needs was taken), is answered with the stored recovery of the T' state it differs
// from, without search; the answer is executed on the PDDL from the observed state.
#include <catch2/catch.hpp>
#include <set>

#include "planner/plan.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;

namespace {

// The variables the stored recovery of `id` reads or writes.
std::set<int> recovery_variables(const TransitionSystem& ts, int id) {
  std::set<int> vars;
  for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s]) {
    const sas::Operator& op = ts.task().operators[ts.next_op[s]];
    for (const sas::Fact& f : op.preconditions) vars.insert(f.var);
    for (const sas::Effect& e : op.effects) {
      vars.insert(e.var);
      for (const sas::Fact& f : e.conditions) vars.insert(f.var);
    }
  }
  return vars;
}

bool touches(const sas::Operator& op, const std::set<int>& vars) {
  for (const sas::Fact& f : op.preconditions)
    if (vars.count(f.var)) return true;
  for (const sas::Effect& e : op.effects)
    if (vars.count(e.var)) return true;
  return false;
}

// Seeds of T' with a stored recovery, each changed by an action that touches neither the
// recovery nor the kernel it rejoins; returns how many such states outside T' were answered
// and checked.
int check_moved_on_seeds(const TransitionSystem& ts, int at_most) {
  const RepairContext ctx(ts);
  int checked = 0;
  for (int id = 0; id < ts.num_states() && checked < at_most; ++id) {
    const auto kind = static_cast<StateKind>(ts.kind[id]);
    if ((kind != StateKind::Exogenous && kind != StateKind::NoEffect) || ts.next_op[id] < 0 ||
        ts.cost_to_go[id] == kNoPath)
      continue;
    const std::vector<int> seed = ts.state(id);
    std::set<int> vars = recovery_variables(ts, id);
    for (const sas::Fact& f : ts.kernels[ts.rejoin_step[id]]) vars.insert(f.var);
    for (int op = 0; op < ts.task().num_operators(); ++op) {
      if (touches(ts.task().operators[op], vars) || !planner::is_applicable(ts.task(), seed, op))
        continue;
      const std::vector<int> moved = planner::successor(ts.task(), seed, op);
      if (moved == seed || ts.find(moved) >= 0) continue;
      RepairQuery query;
      query.observation =
          ctx.observations().read(test::observed(test::fluent_atoms(ts.task(), moved)), "s.json");
      if (query.observation.outside() || query.observation.state != moved) continue;
      INFO("T' state " << id << " changed by " << ts.task().operators[op].name);
      const RepairAnswer answer = repair(ctx, query);
      CHECK(answer.status == RepairStatus::Repaired);
      CHECK(answer.adapted_from >= 0);
      CHECK(answer.expanded == 0);
      CHECK(test::check_in_world(ts, query.observation, answer).valid);
      ++checked;
      break;
    }
  }
  return checked;
}

}  // namespace

TEST_CASE(
    "a failure state changed where neither its stored recovery nor the rest of the plan looks "
    "is answered from T' without search, and the answer holds in the PDDL",
    "[reactive][repair]") {
  const auto planned = test::plan_pddl(test::source_dir() / "domains/mars/domain.pddl",
                                       test::source_dir() / "problems/mars/paper.pddl");
  REQUIRE(planned);
  const TransitionSystem ts = extend(planned->task, planned->plan, {}, planned->pddl);
  CHECK(check_moved_on_seeds(ts, 20) > 0);
}

TEST_CASE(
    "failure states of benchmark plans changed where nothing looks are answered from T' "
    "without search",
    "[reactive][repair][benchmarks]") {
  const auto benchmarks = test::benchmarks_dir();
  if (!benchmarks) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  for (const char* name : {"rovers", "logistics00", "satellite"}) {
    INFO(name);
    const auto planned =
        test::plan_pddl(*benchmarks / name / "domain.pddl", *benchmarks / name / "p04.pddl");
    REQUIRE(planned);
    const TransitionSystem ts = extend(planned->task, planned->plan, {}, planned->pddl);
    CHECK(check_moved_on_seeds(ts, 10) > 0);
  }
}
