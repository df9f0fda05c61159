// The temporal planner on hand-built temporal tasks: the simple temporal network refuses
// an inconsistent ordering and takes it back cleanly, rescheduling overlaps independent
// actions, the plan check catches broken plans, and the planner solves a task that needs
// required concurrency (a fuse mended while a match burns), through the snap search.
#include <fmt/format.h>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "planner/temporal/compressed_task.h"
#include "planner/temporal/makespan_bound.h"
#include "planner/temporal/partial_plan.h"
#include "planner/temporal/plan_check.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/snap_compilation.h"
#include "planner/temporal/snap_search.h"
#include "planner/temporal/snap_sequence.h"
#include "planner/temporal/stn.h"
#include "planner/temporal/temporal_plan.h"
#include "planner/temporal/temporal_solve.h"
#include "temporal_toy_tasks.h"

using namespace mars;
using namespace mars::planner;
using namespace mars::planner::temporal;

namespace {

int start_of(const sas::TemporalTask& task, const std::string& name) {
  for (const sas::DurativeAction& a : task.actions)
    if (a.name == name) return a.start_operator;
  FAIL("no action " << name);
  return -1;
}
int end_of(const sas::TemporalTask& task, const std::string& name) {
  for (const sas::DurativeAction& a : task.actions)
    if (a.name == name) return a.end_operator;
  FAIL("no action " << name);
  return -1;
}

const TemporalStep& step_named(const SnapActions& snaps, const TemporalPlan& plan,
                               const std::string& name) {
  for (const TemporalStep& s : plan.steps)
    if (s.action >= 0 && snaps.action(s.action).name == name) return s;
  FAIL("the plan has no " << name);
  return plan.steps.front();
}

}  // namespace

TEST_CASE("STN: a duration the orderings cannot fit is refused and undone", "[temporal]") {
  SimpleTemporalNetwork stn;
  const int a = stn.add_point();
  const int b = stn.add_point();
  REQUIRE(stn.add_constraint(a, b, 5));  // b at least 5 after a
  CHECK(stn.earliest(b) == Approx(5));
  const std::size_t mark = stn.mark();
  CHECK_FALSE(stn.add_constraint(b, a, -3));  // b at most 3 after a: a positive cycle
  CHECK(stn.mark() == mark);
  CHECK(stn.earliest(a) == Approx(0));
  CHECK(stn.earliest(b) == Approx(5));
  REQUIRE(stn.add_constraint(b, a, -7));  // at most 7 after: fine, nothing moves
  CHECK(stn.earliest(a) == Approx(0));
  const int c = stn.add_point();
  REQUIRE(stn.add_constraint(b, c, 1));
  REQUIRE(stn.add_constraint(c, a, -10));  // c at most 10 after a: a must not move
  CHECK(stn.earliest(c) == Approx(6));
  stn.undo_to(mark);
  CHECK(stn.size() == 2);
  CHECK(stn.earliest(b) == Approx(5));
}

TEST_CASE("STN: an end pushed later drags its start and what follows the start", "[temporal]") {
  SimpleTemporalNetwork stn;
  const int q = stn.add_point();
  const int p = stn.add_point();
  const int s = stn.add_point();
  const int e = stn.add_point();
  const int x = stn.add_point();
  REQUIRE(stn.add_constraint(q, p, 7));   // p at 7
  REQUIRE(stn.add_constraint(s, e, 2));   // a duration of exactly 2 ...
  REQUIRE(stn.add_constraint(e, s, -2));  // ... from s to e
  REQUIRE(stn.add_constraint(s, x, 1));   // x after s
  REQUIRE(stn.add_constraint(p, e, 0));   // e not before p: e at 7, so s at 5, x at 6
  CHECK(stn.earliest(e) == Approx(7));
  CHECK(stn.earliest(s) == Approx(5));
  CHECK(stn.earliest(x) == Approx(6));
  // q after x closes the cycle q -> p -> e -> s -> x -> q of length 6 > 0.
  CHECK_FALSE(stn.add_constraint(x, q, 0));
  CHECK(stn.earliest(q) == Approx(0));
  CHECK(stn.earliest(x) == Approx(6));
  REQUIRE(stn.add_constraint(q, x, 0));  // the other way round is fine
}

TEST_CASE("partial plan: an ordering the durations forbid is pruned", "[temporal]") {
  const sas::TemporalTask task = test::lamp_too_short();
  const SnapActions snaps(task);
  PartialPlan partial(snaps, 0.001);
  REQUIRE(partial.append(start_of(task, "switch")));
  // Refused at work's start already: switch's end breaks work's invariant, so work must
  // end first, at 20.001 at the earliest, and switch ends at 10.
  CHECK_FALSE(partial.append(start_of(task, "work")));
  CHECK(partial.size() == 1);
  CHECK(partial.running_start(0) == 0);
  CHECK(partial.running_start(1) < 0);
  CHECK(partial.makespan_bound() == Approx(10));
  // Without switch running, work starts (and cannot end: its invariant does not hold).
  partial.truncate(0);
  CHECK(partial.num_running() == 0);
  REQUIRE(partial.append(start_of(task, "work")));
  CHECK(partial.makespan_bound() == Approx(20));
  // The search finds nothing: every way is pruned by the network.
  TemporalHeuristic heuristic(snaps);
  ResourceLimits limits(30.0, std::nullopt);
  const SnapSearchResult r = snap_search(snaps, heuristic, limits, {});
  CHECK(r.end == SnapSearchEnd::Exhausted);
  CHECK(r.stn_pruned > 0);
}

TEST_CASE("rescheduling overlaps two independent actions", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  const SnapActions snaps(task);
  // One after the other, as a sequential planner gives them.
  const std::vector<int> sequence = {start_of(task, "move r1 w1 w2"), end_of(task, "move r1 w1 w2"),
                                     start_of(task, "move r2 w3 w4"),
                                     end_of(task, "move r2 w3 w4")};
  const std::optional<TemporalPlan> plan = schedule(snaps, sequence, 0.001, 0.001);
  REQUIRE(plan);
  REQUIRE(plan->num_actions() == 2);
  CHECK(plan->steps[0].start == Approx(0));
  CHECK(plan->steps[1].start == Approx(0));
  CHECK(plan->makespan == Approx(5));
  CHECK(check_plan(snaps, *plan).valid);
}

TEST_CASE("plan check: broken temporal plans are refused with the reason", "[temporal]") {
  const sas::TemporalTask task = test::match_cellar(1, 1);
  const SnapActions snaps(task);
  const int light = 0, mend = 1;
  auto plan_of = [&](double light_at, double mend_at, double mend_duration) {
    TemporalPlan p;
    p.steps = {{light, snaps.action(light).start_operator, light_at, 5},
               {mend, snaps.action(mend).start_operator, mend_at, mend_duration}};
    for (const TemporalStep& s : p.steps) p.makespan = std::max(p.makespan, s.end());
    return p;
  };
  SECTION("valid: the fuse mended while the match burns") {
    const PlanCheck c = check_plan(snaps, plan_of(0, 0.001, 2));
    CHECK(c.valid);
  }
  SECTION("the match lit at the same time as the mending starts") {
    const PlanCheck c = check_plan(snaps, plan_of(0, 0, 2));
    CHECK_FALSE(c.valid);
    CHECK(c.reason.find("same time") != std::string::npos);
  }
  SECTION("closer than epsilon") {
    TemporalPlan p = plan_of(0, 0.0005, 2);
    const PlanCheck c = check_plan(snaps, p);
    CHECK_FALSE(c.valid);
    CHECK(c.reason.find("apart") != std::string::npos);
  }
  SECTION("the match burns out while the fuse is mended") {
    const PlanCheck c = check_plan(snaps, plan_of(0, 3.5, 2));
    CHECK_FALSE(c.valid);
    CHECK(c.reason.find("over-all") != std::string::npos);
    CHECK(c.time == Approx(5));
  }
  SECTION("a duration other than the action's") {
    const PlanCheck c = check_plan(snaps, plan_of(0, 0.001, 1));
    CHECK_FALSE(c.valid);
    CHECK(c.reason.find("duration") != std::string::npos);
  }
  SECTION("the goal not reached") {
    TemporalPlan p = plan_of(0, 0.001, 2);
    p.steps.pop_back();
    const PlanCheck c = check_plan(snaps, p);
    CHECK_FALSE(c.valid);
    CHECK(c.reason.find("goal") != std::string::npos);
  }
}

TEST_CASE("required concurrency: the compressed task has no plan, the snap search has",
          "[temporal]") {
  const sas::TemporalTask task = test::match_cellar(2, 2);
  const SnapActions snaps(task);
  const CompressedTask compressed = compress(snaps);
  CHECK(compressed.dropped == 0);
  ResourceLimits limits(60.0, std::nullopt);
  const SearchResult classical = solve(compressed.task, {}, limits);
  CHECK(classical.status == SearchStatus::Unsolvable);

  TemporalConfig config;
  const TemporalResult result = solve_temporal(task, config, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  REQUIRE(result.plan);
  CHECK(check_plan(snaps, *result.plan).valid);
  CHECK(result.found_by != "compressed-search");
  // Each mending runs inside the burning of the match it uses.
  for (const TemporalStep& s : result.plan->steps) {
    const std::string& name = snaps.action(s.action).name;
    if (name.rfind("mend_fuse", 0) != 0) continue;
    const std::string match = name.substr(name.size() - 2);
    const TemporalStep& light = step_named(snaps, *result.plan, "light_match " + match);
    CHECK(s.start > light.start);
    CHECK(s.end() < light.end());
  }
  // Two fuses, one hand: 2 + 2 mending inside a match's 5, so one match would do.
  CHECK(result.plan->makespan <= 5.0 + 1e-9);
}

TEST_CASE("the compressed route: independent actions planned and overlapped", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  ResourceLimits limits(60.0, std::nullopt);
  const TemporalResult result = solve_temporal(task, {}, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  CHECK(result.plan->makespan == Approx(5));
  CHECK(result.plan->num_actions() == 2);
  const SnapActions snaps(task);
  CHECK(check_plan(snaps, *result.plan).valid);
}

TEST_CASE("the snap search alone plans independent actions too", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  TemporalConfig config;
  config.strategy = "snap";
  ResourceLimits limits(60.0, std::nullopt);
  const TemporalResult result = solve_temporal(task, config, limits);
  REQUIRE(result.status == SearchStatus::Solved);
  CHECK(result.plan->makespan == Approx(5));
}

TEST_CASE("bad temporal configuration is a usage error", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  ResourceLimits limits;
  TemporalConfig config;
  config.epsilon = 0;
  CHECK_THROWS_AS(solve_temporal(task, config, limits), UsageError);
  config.epsilon = 0.001;
  config.strategy = "nonsense";
  CHECK_THROWS_AS(solve_temporal(task, config, limits), UsageError);
}

TEST_CASE("agents: one agent does one action at a time, two agents side by side", "[temporal]") {
  const sas::TemporalTask task = test::two_robots();
  const SnapActions snaps(task);
  std::vector<int> one_agent(snaps.num_operators(), 0);
  std::vector<int> two_agents(snaps.num_operators(), -1);
  for (int a = 0; a < snaps.num_actions(); ++a) {
    two_agents[snaps.action(a).start_operator] = a;
    two_agents[snaps.action(a).end_operator] = a;
  }
  ResourceLimits limits(60.0, std::nullopt);
  for (const std::string strategy : {"auto", "snap"}) {
    TemporalConfig config;
    config.strategy = strategy;
    config.owner = one_agent;
    const TemporalResult alone = solve_temporal(task, config, limits);
    REQUIRE(alone.plan);
    CHECK(alone.plan->makespan == Approx(8.001));
    CHECK(check_plan(snaps, *alone.plan).valid);
    config.owner = two_agents;
    const TemporalResult team = solve_temporal(task, config, limits);
    REQUIRE(team.plan);
    CHECK(team.plan->makespan == Approx(5));
  }
}

TEST_CASE("relaxed makespan bound: no plan is shorter", "[temporal]") {
  {
    const sas::TemporalTask task = test::two_robots();
    const SnapActions snaps(task);
    MakespanBound bound(snaps);
    const std::vector<double> at_zero(task.task.num_variables(), 0.0);
    CHECK(bound.evaluate(task.task.initial_state, at_zero, {}) == Approx(5));
    // r1 started its move at 2: it cannot arrive before 7.
    std::vector<int> state = task.task.initial_state;
    state[0] = 0;
    CHECK(bound.evaluate(state, at_zero, {{0, 2.0}}) == Approx(7));
  }
  {
    const sas::TemporalTask task = test::match_cellar(2, 1);
    const SnapActions snaps(task);
    MakespanBound bound(snaps);
    const std::vector<double> at_zero(task.task.num_variables(), 0.0);
    // A mending takes 2 (the relaxation ignores that one hand does one at a time).
    CHECK(bound.evaluate(task.task.initial_state, at_zero, {}) == Approx(2));
  }
  {
    const sas::TemporalTask task = test::lamp_too_short();
    const SnapActions snaps(task);
    MakespanBound bound(snaps);
    const std::vector<double> at_zero(task.task.num_variables(), 0.0);
    CHECK(bound.evaluate(task.task.initial_state, at_zero, {}) == Approx(20));
    std::vector<int> spent = task.task.initial_state;
    spent[2] = 0;  // no fresh switch: the lamp never lights
    CHECK(bound.evaluate(spent, at_zero, {}) == MakespanBound::kUnreachable);
  }
}

TEST_CASE("partial plan: a third mending does not fit in one match, known at its start",
          "[temporal]") {
  const sas::TemporalTask task = test::match_cellar(3, 1);
  const SnapActions snaps(task);
  PartialPlan partial(snaps, 0.001);
  REQUIRE(partial.append(start_of(task, "light_match m1")));
  for (const char* fuse : {"f1", "f2"}) {
    const std::string mend = fmt::format("mend_fuse {} m1", fuse);
    REQUIRE(partial.append(start_of(task, mend)));
    REQUIRE(partial.append(end_of(task, mend)));
  }
  CHECK(partial.time(4) == Approx(4.002));  // the second mending ends
  // The third would end at 6.003, after the match went out at 5.
  CHECK_FALSE(partial.append(start_of(task, "mend_fuse f3 m1")));
  REQUIRE(partial.append(end_of(task, "light_match m1")));
  CHECK(partial.time(5) == Approx(5));
}

TEST_CASE("snap compilation: a classical task whose plans are sequences of happenings",
          "[temporal]") {
  ResourceLimits limits(60.0, std::nullopt);
  {
    // Two mendings fit in one burning match: the compiled plan schedules.
    const sas::TemporalTask task = test::match_cellar(2, 1);
    const SnapActions snaps(task);
    const SnapCompilation compiled = compile_snaps(snaps);
    REQUIRE(compiled.task.num_operators() == snaps.num_operators());
    const SearchResult classical = solve(compiled.task, {}, limits);
    REQUIRE(classical.plan);
    std::vector<int> sequence;
    for (const int op : classical.plan->operators) sequence.push_back(compiled.snap_op[op]);
    const std::optional<TemporalPlan> plan = schedule(snaps, sequence, 0.001, 0.001);
    REQUIRE(plan);
    CHECK(check_plan(snaps, *plan).valid);
    CHECK(plan->makespan <= 5 + 1e-9);
  }
  {
    // The lamp is no longer on than the work it must light: the compiled task has a plan
    // (durations left out), which the network refuses.
    const sas::TemporalTask task = test::lamp_too_short();
    const SnapActions snaps(task);
    const SnapCompilation compiled = compile_snaps(snaps);
    const SearchResult classical = solve(compiled.task, {}, limits);
    REQUIRE(classical.plan);
    std::vector<int> sequence;
    for (const int op : classical.plan->operators) sequence.push_back(compiled.snap_op[op]);
    CHECK(sequence_runs(snaps, sequence, true));
    CHECK_FALSE(schedule(snaps, sequence, 0.001, 0.001));
    TemporalConfig config;
    config.strategy = "compiled";
    CHECK(solve_temporal(task, config, limits).status == SearchStatus::Incomplete);
  }
}
