// The hand-written plans in tests/data/plans on benchmark problems: accepted with the right
// cost, and variants of them rejected at the right step for the right reason.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "tests/validate/helpers.h"

using namespace mars;
using namespace mars::validate;
using mars::test::has_reason;
using mars::test::load_benchmark;
using mars::test::plan_text;
using mars::test::replace_once;

TEST_CASE("hand-written benchmark plans are valid with the right cost", "[validate][benchmarks]") {
  struct Case {
    const char* domain;
    const char* plan;
    int steps;
    double cost;
    bool unit_cost;
  };
  const Case cases[] = {
      {"gripper", "gripper-p01.plan", 11, 11, true},
      {"gripper", "gripper-p01.json", 11, 11, true},
      {"blocks", "blocks-p01.plan", 6, 6, true},
      {"logistics00", "logistics00-p01.plan", 20, 20, true},
      {"miconic-fulladl", "miconic-fulladl-p01.plan", 6, 6, true},
      {"elevators", "elevators-p01.plan", 14, 44, false},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.plan) {
      auto task = load_benchmark(c.domain, "p01");
      if (!task) return;
      const auto report =
          validate_plan_text(task->domain, task->problem, plan_text(c.plan), c.plan);
      INFO(report.to_text());
      CHECK(report.valid);
      CHECK(report.plan_length == c.steps);
      CHECK(report.cost == c.cost);
      CHECK(report.unit_cost == c.unit_cost);
      REQUIRE(report.reported_cost);
      CHECK(*report.reported_cost == c.cost);
    }
  }
}

TEST_CASE("gripper: a skipped move makes the next drop inapplicable", "[validate][benchmarks]") {
  auto task = load_benchmark("gripper", "p01");
  if (!task) return;
  // Without the first move the robot is still in rooma when it drops ball1 in roomb.
  const std::string plan = replace_once(plan_text("gripper-p01.plan"), "(move rooma roomb)\n", "");
  const auto report = validate_plan_text(task->domain, task->problem, plan, "gripper.plan");
  REQUIRE(report.issues.size() == 1);
  const auto& issue = report.issues[0];
  CHECK(issue.kind == IssueKind::NotApplicable);
  CHECK(issue.step == 3);
  CHECK(issue.line == 4);
  CHECK(issue.action == "(drop ball1 roomb left)");
  CHECK(issue.reasons == std::vector<std::string>{"(at-robby roomb) is false"});
  CHECK(report.steps_executed == 2);
  CHECK_THAT(
      report.to_text(),
      Catch::StartsWith("not valid: step 3 (line 4): (drop ball1 roomb left) is not applicable"));
}

TEST_CASE("blocks: an unknown action and wrong arity", "[validate][benchmarks]") {
  auto task = load_benchmark("blocks", "p01");
  if (!task) return;
  auto unknown = validate_plan_text(
      task->domain, task->problem,
      replace_once(plan_text("blocks-p01.plan"), "(STACK C B)", "(PUT-ON C B)"), "b.plan");
  REQUIRE(unknown.issues.size() == 1);
  CHECK(unknown.issues[0].kind == IssueKind::UnknownAction);
  CHECK(unknown.issues[0].step == 4);
  CHECK_THAT(unknown.issues[0].message, Catch::Contains("no action 'put-on'"));

  auto arity = validate_plan_text(
      task->domain, task->problem,
      replace_once(plan_text("blocks-p01.plan"), "(PICK-UP D)", "(PICK-UP D C)"), "b.plan");
  REQUIRE(arity.issues.size() == 1);
  CHECK(arity.issues[0].kind == IssueKind::WrongArity);
  CHECK(arity.issues[0].step == 5);
  CHECK_THAT(arity.issues[0].message, Catch::Contains("has 2 arguments, but pick-up takes 1"));

  // A second pick-up while the hand holds B.
  auto twice =
      validate_plan_text(task->domain, task->problem, "(pick-up b)\n(pick-up c)\n", "b.plan");
  REQUIRE(twice.issues.size() == 1);
  CHECK(twice.issues[0].step == 2);
  CHECK(twice.issues[0].reasons == std::vector<std::string>{"(handempty) is false"});
}

TEST_CASE("logistics00: an unknown object and a goal not reached", "[validate][benchmarks]") {
  auto task = load_benchmark("logistics00", "p01");
  if (!task) return;
  auto object = validate_plan_text(
      task->domain, task->problem,
      replace_once(plan_text("logistics00-p01.plan"), "(fly-airplane apn1 apt2 apt1)",
                   "(fly-airplane apn2 apt2 apt1)"),
      "l.plan");
  REQUIRE(object.issues.size() == 1);
  CHECK(object.issues[0].kind == IssueKind::UnknownObject);
  CHECK(object.issues[0].step == 13);
  CHECK(object.issues[0].line == 15);

  // Stop before the last unload: obj23 stays in the truck.
  auto goal =
      validate_plan_text(task->domain, task->problem,
                         replace_once(plan_text("logistics00-p01.plan"),
                                      "19.000: (unload-truck obj23 tru1 pos1) [1.000]\n", ""),
                         "l.plan");
  CHECK(goal.steps_executed == 19);
  // The trailer says 20 steps: the goal and the cost are both wrong.
  REQUIRE(goal.issues.size() == 2);
  CHECK(goal.issues[0].kind == IssueKind::GoalNotReached);
  CHECK(goal.issues[0].reasons == std::vector<std::string>{"(at obj23 pos1) is false"});
  CHECK(goal.issues[1].kind == IssueKind::CostMismatch);
}

TEST_CASE("miconic-fulladl: conditional effects of stop and its quantified precondition",
          "[validate][benchmarks]") {
  auto task = load_benchmark("miconic-fulladl", "p01");
  if (!task) return;
  // Without the stop at f1, p1 never boards: the stop at f3 serves nobody (its `when`
  // needs p1 boarded) but boards p0, who is served at f2.
  auto report =
      validate_plan_text(task->domain, task->problem,
                         "(up f0 f1)\n(up f1 f3)\n(stop f3)\n(down f3 f2)\n(stop f2)\n", "m.plan");
  REQUIRE(report.issues.size() == 1);
  CHECK(report.issues[0].kind == IssueKind::GoalNotReached);
  CHECK(report.issues[0].reasons ==
        std::vector<std::string>{"(forall (?p - passenger) (served ?p)) is false in 1 of 2 cases:",
                                 "  for ?p = p1: (served p1) is false"});

  // up's precondition forall: nobody going down may be on board. In p01 nobody is going
  // down, so driving up with passengers aboard is fine...
  CHECK(validate_plan_text(task->domain, task->problem, plan_text("miconic-fulladl-p01.plan"),
                           "m.plan")
            .valid);
  // ...but a stop where the lift is not fails on (lift-at f2).
  auto stop = validate_plan_text(task->domain, task->problem, "(up f0 f1)\n(stop f2)\n", "m.plan");
  REQUIRE(stop.issues.size() == 1);
  CHECK(stop.issues[0].step == 2);
  CHECK(has_reason(stop.issues[0], "(lift-at f2) is false"));
}

TEST_CASE("miconic-fulladl: a passenger going down blocks the lift going up",
          "[validate][benchmarks]") {
  auto task = load_benchmark("miconic-fulladl", "p01");
  if (!task) return;
  // The same problem with p0 (origin f3, destination f2) marked going_down: after boarding
  // p0 at f3 the lift may not go up.
  task->problem.init.push_back(task->problem.init.front());
  auto& atom = task->problem.init.back();
  atom.predicate = "going_down";
  atom.args.resize(1);
  atom.args[0].name = "p0";
  auto report = validate_plan_text(task->domain, task->problem,
                                   "(up f0 f3)\n(stop f3)\n(down f3 f1)\n(up f1 f2)\n", "m.plan");
  REQUIRE(report.issues.size() == 1);
  const auto& issue = report.issues[0];
  CHECK(issue.step == 4);
  CHECK(issue.reasons ==
        std::vector<std::string>{
            "(forall (?p - passenger) (imply (going_down ?p) (not (boarded ?p)))) is false in 1 of "
            "2 cases:",
            "  for ?p = p0: (going_down p0) holds, but (not (boarded p0)) does not"});
}

TEST_CASE("elevators: action costs, a wrong cost trailer and an object of the wrong type",
          "[validate][benchmarks]") {
  auto task = load_benchmark("elevators", "p01");
  if (!task) return;
  auto cost = validate_plan_text(
      task->domain, task->problem,
      replace_once(plan_text("elevators-p01.plan"), "; cost = 44", "; cost = 14"), "e.plan");
  REQUIRE(cost.issues.size() == 1);
  CHECK(cost.issues[0].kind == IssueKind::CostMismatch);
  CHECK(cost.cost == 44);
  CHECK_THAT(cost.issues[0].message, Catch::Contains("states cost 14, but the plan costs 44"));

  // fast0 is a fast-elevator, not a slow one.
  auto type =
      validate_plan_text(task->domain, task->problem, "(move-up-slow fast0 n0 n2)\n", "e.plan");
  REQUIRE(type.issues.size() == 1);
  CHECK(type.issues[0].kind == IssueKind::WrongType);
  CHECK_THAT(
      type.issues[0].message,
      Catch::Contains(
          "argument 1 is fast0, of type fast-elevator, but parameter ?lift of move-up-slow needs "
          "type slow-elevator"));
  // A passenger cannot be an elevator, though slow and fast elevators are both elevators.
  auto board =
      validate_plan_text(task->domain, task->problem, "(board p2 p1 n2 n0 n1)\n", "e.plan");
  REQUIRE(board.issues.size() == 1);
  CHECK(board.issues[0].kind == IssueKind::WrongType);
  // A false atom says what holds instead: the elevator is already at n1.
  auto twice = validate_plan_text(
      task->domain, task->problem,
      "(move-down-slow slow0-0 n2 n1)\n(move-down-slow slow0-0 n2 n1)\n", "e.plan");
  REQUIRE(twice.issues.size() == 1);
  CHECK(twice.issues[0].step == 2);
  CHECK(twice.issues[0].reasons ==
        std::vector<std::string>{"(lift-at slow0-0 n2) is false (true: (lift-at slow0-0 n1))"});
  // The costs of the executed prefix: board is free, the slow move n2 -> n1 costs 6.
  auto prefix =
      validate_plan_text(task->domain, task->problem,
                         "(board p2 slow0-0 n2 n0 n1)\n(move-down-slow slow0-0 n2 n1)\n", "e.plan");
  CHECK(prefix.cost == 6);
}
