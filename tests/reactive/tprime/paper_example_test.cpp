// The paper's section 4 on the hand-built SAS+ task: T, T' with the detour, and the three
// repairs (blocked path, lander moved in sight, lander out of reach).
#include <algorithm>
#include <catch2/catch.hpp>

#include "core/error.h"
#include "planner/plan_file.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/transition_system.h"
#include "reactive/tprime/ts_file.h"
#include "tests/reactive/paper_task.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::vector<std::string> actions(const sas::Task& task, const std::vector<int>& ops) {
  std::vector<std::string> out;
  for (int op : ops) out.push_back(task.operators[op].name);
  return out;
}

bool has_transition(const TransitionSystem& ts, int from, int to, const std::string& name) {
  bool found = false;
  ts.for_each_transition([&](int f, int t, int op) {
    found = found || (f == from && t == to && ts.task().operators[op].name == name);
  });
  return found;
}

// Runs the recovery and the rest of the plan from `state`; true when the goal holds.
bool reaches_goal(const TransitionSystem& ts, std::vector<int> state, const RepairAnswer& a) {
  std::vector<int> ops = a.recovery;
  for (int i = a.resume_step; i < ts.plan_length(); ++i) ops.push_back(ts.plan.operators[i]);
  for (int op : ops) {
    if (!planner::is_applicable(ts.task(), state, op)) return false;
    state = planner::successor(ts.task(), state, op);
  }
  return planner::satisfies_goal(ts.task(), state);
}

ExtendOptions rover_options() {
  ExtendOptions options;
  options.agent = "rover-a";
  return options;
}

}  // namespace

TEST_CASE("basic T of the paper's plan has s0..s3 and kernels regress the goal",
          "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  REQUIRE(ts.plan_state_ids.size() == 4);
  std::vector<int> ids = ts.plan_state_ids;
  std::sort(ids.begin(), ids.end());
  CHECK(std::unique(ids.begin(), ids.end()) == ids.end());  // four distinct states
  CHECK(ts.kernels[3] == task.goal);
  // K_2 = pre(communicate) = rover at w1, lander at w2, analysis held.
  const std::vector<int> s2 = ts.state(ts.plan_state_ids[2]);
  CHECK(ts.kernels[2].size() == 3);
  // K_1 does not need the path w2-w1 any more (the rest of the plan never reads it).
  const std::vector<int> blocked_s1 =
      test::with_atoms(task, ts.state(ts.plan_state_ids[1]), {"(not (path w2 w1))"});
  CHECK(satisfies(blocked_s1, ts.kernels[1]));
  CHECK_FALSE(satisfies(test::with_atoms(task, s2, {"(at-lander lander-l w3)"}), ts.kernels[2]));
  for (int i = 0; i <= 3; ++i) CHECK(ts.on_plan_step[ts.plan_state_ids[i]] == i);
  CHECK(ts.cost_to_go[ts.plan_state_ids[0]] == 3);
}

TEST_CASE("T' holds the paper's detour navigate w2->w3, w3->w1 back to s1", "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  for (Match match : {Match::Kernel, Match::Exact}) {
    ExtendOptions options = rover_options();
    options.match = match;
    const TransitionSystem ts = extend(task, test::paper_plan(task), options);
    const int s0 = ts.plan_state_ids[0], s1 = ts.plan_state_ids[1];
    const int s4 = ts.find(test::with_atoms(task, ts.state(s0), {"(at rover-a w3)"}));
    REQUIRE(s4 >= 0);
    CHECK(ts.kind_of(s4) == StateKind::NoEffect);
    CHECK(has_transition(ts, s0, s4, "navigate rover-a w2 w3"));
    CHECK(has_transition(ts, s4, s1, "navigate rover-a w3 w1"));
    // Only the rover's own operators are used.
    ts.for_each_transition([&](int, int, int op) {
      CHECK(ts.task().operators[op].name.find("rover-a") != std::string::npos);
    });
  }
}

TEST_CASE("repair with the path w2-w1 blocked in s0 returns the detour", "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation =
      observation_of_state(test::with_atoms(task, task.initial_state, {"(not (path w2 w1))"}));
  const RepairAnswer a = repair(ctx, query);
  CHECK(a.status == RepairStatus::Repaired);
  REQUIRE(a.state_id >= 0);
  CHECK(ts.kind_of(a.state_id) == StateKind::Exogenous);
  CHECK(actions(task, a.recovery) ==
        std::vector<std::string>{"navigate rover-a w2 w3", "navigate rover-a w3 w1"});
  CHECK(a.resume_step == 1);
  CHECK(a.recovery_cost == 2);
  CHECK(reaches_goal(ts, query.observation.state, a));

  SECTION("exact matching (the paper's mode) cannot rejoin: the path stays blocked") {
    ExtendOptions options = rover_options();
    options.match = Match::Exact;
    const TransitionSystem exact = extend(task, test::paper_plan(task), options);
    const int id = exact.find(query.observation.state);
    REQUIRE(id >= 0);
    CHECK(exact.cost_to_go[id] == kNoPath);
  }
}

TEST_CASE("the first situation: navigate w2 w1 had no effect", "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation = observation_of_state(task.initial_state);
  CHECK(repair(ctx, query).status == RepairStatus::OnPlan);
  query.failed_step = 1;
  const RepairAnswer a = repair(ctx, query);
  CHECK(a.status == RepairStatus::Repaired);
  CHECK(actions(task, a.recovery) ==
        std::vector<std::string>{"navigate rover-a w2 w3", "navigate rover-a w3 w1"});
  CHECK(a.resume_step == 1);
  CHECK(reaches_goal(ts, query.observation.state, a));
}

TEST_CASE("lander moved to w3, in sight of w1: communicate directly to the goal",
          "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation = observation_of_state(
      test::with_atoms(task, ts.state(ts.plan_state_ids[2]), {"(at-lander lander-l w3)"}));
  const RepairAnswer a = repair(ctx, query);
  CHECK(a.status == RepairStatus::Repaired);
  CHECK(actions(task, a.recovery) ==
        std::vector<std::string>{"communicate-rock-data rover-a lander-l w1 w1 w3"});
  CHECK(a.resume_step == 3);
  CHECK(reaches_goal(ts, query.observation.state, a));
}

TEST_CASE("lander out of every waypoint's sight: the rover needs help", "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation = observation_of_state(
      test::with_atoms(task, ts.state(ts.plan_state_ids[2]), {"(at-lander lander-l w4)"}));
  const RepairAnswer a = repair(ctx, query);
  CHECK(a.state_id >= 0);
  CHECK(a.status == RepairStatus::NeedsHelp);
  CHECK(a.recovery.empty());
  CHECK_FALSE(a.budget_hit);  // the rover's whole space was searched
}

TEST_CASE("a state outside T' (two variables changed) is repaired online", "[reactive][paper]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const RepairContext ctx(ts);
  RepairQuery query;
  query.observation = observation_of_state(test::with_atoms(
      task, task.initial_state, {"(not (path w2 w1))", "(not (path w3 w1))", "(at rover-a w3)"}));
  REQUIRE(ts.find(query.observation.state) < 0);
  RepairAnswer a = repair(ctx, query);
  // w1 cannot be reached: w2->w1 and w3->w1 are blocked, and the rock at w1 is sampled only there:
  // no other agent's actions (the lander's) reach it either, so nobody is asked.
  CHECK(a.status == RepairStatus::NoHelper);
  CHECK_THAT(a.reason, Catch::Contains("nobody can help"));
  query.observation = observation_of_state(test::with_atoms(
      task, task.initial_state, {"(not (path w2 w1))", "(at-lander lander-l w3)"}));
  REQUIRE(ts.find(query.observation.state) < 0);
  a = repair(ctx, query);
  CHECK(a.status == RepairStatus::RepairedOnline);
  // Rejoining before step 3 would need the lander at w2 again; the recovery goes to the goal.
  CHECK(a.resume_step == 3);
  CHECK(reaches_goal(ts, query.observation.state, a));
}

TEST_CASE("ts.json round trip keeps T' and its answers", "[reactive][ts-json]") {
  const sas::Task task = test::paper_task();
  const TransitionSystem ts = extend(task, test::paper_plan(task), rover_options());
  const TransitionSystem back = read_ts_json_text(ts_to_json(ts).dump(), "ts.json");
  CHECK(back.num_states() == ts.num_states());
  CHECK(back.num_transitions() == ts.num_transitions());
  CHECK(std::ranges::equal(back.cost_to_go.span(), ts.cost_to_go.span()));
  CHECK(back.kernels == ts.kernels);
  CHECK(back.options.agent == "rover-a");
  for (int id = 0; id < ts.num_states(); ++id) {
    CHECK(back.state(id) == ts.state(id));
    CHECK(back.find(ts.state(id)) == id);
  }

  nlohmann::json broken = ts_to_json(ts);
  broken["next_op"][0] = 100000;
  try {
    read_ts_json_text(broken.dump(), "ts.json");
    FAIL("out-of-range operator accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("next_op[0]") != std::string::npos);
  }
  broken = ts_to_json(ts);
  broken["format"] = "mars-plan";
  CHECK_THROWS_AS(read_ts_json_text(broken.dump(), "ts.json"), InputError);
}

// Not run by default: writes the hand-built paper plan as plan.json to $MARS_WRITE_PLAN,
// for trying the commands while the PDDL front end is being built.
TEST_CASE("write the hand-built paper plan.json", "[.write-plan]") {
  const char* path = std::getenv("MARS_WRITE_PLAN");
  REQUIRE(path != nullptr);
  planner::PlanFile file;
  file.task = test::paper_task();
  file.plan = test::paper_plan(file.task);
  planner::write_plan_file(path, file);
}
