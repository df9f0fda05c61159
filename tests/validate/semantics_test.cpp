// PDDL semantics on the inline ADL domain (tests/validate/helpers.h): each case runs a plan
// and checks the outcome and, for wrong plans, the step and the reason given.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "tests/validate/helpers.h"

using namespace mars;
using namespace mars::validate;
using mars::test::adl_task;
using mars::test::has_reason;

namespace {

ValidationReport run(const std::string& plan, const char* problem = mars::test::kAdlProblem) {
  auto task = adl_task(problem);
  return validate_plan_text(task.domain, task.problem, plan, "t.plan");
}

// The problem with another goal (same objects and init).
std::string with_goal(const std::string& goal) {
  std::string problem = mars::test::kAdlProblem;
  return mars::test::replace_once(problem, "(:goal (and (marked a) (at r1 hall)))",
                                  "(:goal " + goal + ")");
}

const ValidationIssue& only_issue(const ValidationReport& report) {
  REQUIRE(report.issues.size() == 1);
  return report.issues.front();
}

}  // namespace

TEST_CASE("a valid ADL plan: costs from :init, constants, forall and exists",
          "[validate][semantics]") {
  // go a -> b costs 3 (distance a b) and needs (light b); sweep a needs no box in a and some
  // marked room (c); go a -> hall is allowed by (= ?to hall) and costs 1.
  const auto report = run("(go r1 a b)\n(go r1 b a)\n(sweep r1 a)\n(go r1 a hall)\n; cost = 9\n");
  INFO(report.to_text());
  CHECK(report.valid);
  CHECK(report.cost == 3 + 3 + 2 + 1);
  CHECK_FALSE(report.unit_cost);
  CHECK(report.steps_executed == 4);
  CHECK(report.to_text() == "valid, 4 steps, cost 9");
}

TEST_CASE("equality and disjunction in a precondition explain themselves",
          "[validate][semantics]") {
  const auto same = only_issue(run("(go r1 a a)\n"));
  CHECK(same.kind == IssueKind::NotApplicable);
  CHECK(same.step == 1);
  CHECK(same.action == "(go r1 a a)");
  CHECK(has_reason(same, "(not (= a a)) is false: both sides are a"));
  CHECK(same.reasons.size() == 1);

  const auto dark = only_issue(run("(go r1 a d)\n"));
  CHECK(dark.kind == IssueKind::NotApplicable);
  REQUIRE(dark.reasons.size() == 3);
  CHECK(dark.reasons[0] == "(or (light d) (= d hall)) is false: none of its 2 alternatives holds:");
  CHECK(dark.reasons[1] == "  (light d) is false");
  CHECK(dark.reasons[2] == "  (= d hall) is false: d and hall are different objects");
}

TEST_CASE("a false forall names the objects it fails for", "[validate][semantics]") {
  const auto issue = only_issue(run("(go r1 a b)\n(sweep r1 b)\n"));
  CHECK(issue.kind == IssueKind::NotApplicable);
  CHECK(issue.step == 2);
  CHECK(issue.line == 2);
  REQUIRE(issue.reasons.size() == 2);
  CHECK(issue.reasons[0] == "(forall (?b - box) (not (in ?b b))) is false in 1 of 2 cases:");
  CHECK(issue.reasons[1] == "  for ?b = b1: (in b1 b) is true, but must be false");
}

TEST_CASE("a false exists says no choice makes it true", "[validate][semantics]") {
  // No room is marked: sweep's (exists (?y - room) (marked ?y)) fails for all 5 rooms (hall
  // included).
  std::string problem = mars::test::replace_once(mars::test::kAdlProblem, "(marked c)", "");
  const auto issue = only_issue(run("(sweep r1 a)\n", problem.c_str()));
  CHECK(issue.kind == IssueKind::NotApplicable);
  REQUIRE(issue.reasons.size() == 1);
  CHECK(issue.reasons[0] ==
        "(exists (?y - room) (marked ?y)) is false: none of the 5 choices of ?y - room makes it "
        "true");

  // push's exists ranges over heavy boxes: b1 is a box but not heavy, h1 is the only choice.
  const auto push = only_issue(run("(go r1 a b)\n(push r1 b1 b)\n"));
  CHECK(push.step == 2);
  REQUIRE(push.reasons.size() == 2);
  CHECK(push.reasons[0] ==
        "(exists (?h - heavy) (= ?h b1)) is false: no choice of ?h - heavy makes it true:");
  CHECK(push.reasons[1] == "  with ?h = h1: (= h1 b1) is false: h1 and b1 are different objects");
}

TEST_CASE("conditional effects read the state before the action", "[validate][semantics]") {
  // toggle: (when (flag) (not (flag))) (when (not (flag)) (flag)) (when (flag) (other)).
  // From flag false: one toggle sets flag and not other (the third `when` sees the old flag).
  CHECK(run("(toggle)\n", with_goal("(and (flag) (not (other)))").c_str()).valid);
  // A second toggle clears flag and, since flag held before it, adds other.
  CHECK(run("(toggle)\n(toggle)\n", with_goal("(and (not (flag)) (other))").c_str()).valid);
  const auto wrong = run("(toggle)\n", with_goal("(other)").c_str());
  CHECK_FALSE(wrong.valid);
  REQUIRE(wrong.issues.size() == 1);
  CHECK(wrong.issues[0].kind == IssueKind::GoalNotReached);
  CHECK(wrong.issues[0].reasons == std::vector<std::string>{"(other) is false"});
}

TEST_CASE("deletes are applied before adds", "[validate][semantics]") {
  CHECK(run("(flip)\n", with_goal("(flag)").c_str()).valid);
}

TEST_CASE("forall effects and imply preconditions", "[validate][semantics]") {
  // mark-lit marks the lit rooms only (a, b, c); its precondition (imply (flag) (other)) holds
  // vacuously while flag is false.
  CHECK(run("(mark-lit r1)\n", with_goal("(and (marked a) (marked b) (not (marked d)))").c_str())
            .valid);
  const auto issue = only_issue(run("(toggle)\n(mark-lit r1)\n", with_goal("(marked b)").c_str()));
  CHECK(issue.kind == IssueKind::NotApplicable);
  CHECK(issue.step == 2);
  CHECK(issue.reasons == std::vector<std::string>{"(flag) holds, but (other) does not"});
}

TEST_CASE("unknown actions, arity, unknown objects and types are reported at their step",
          "[validate][semantics]") {
  const auto unknown = only_issue(run("(go r1 a b)\n(sweap r1 b)\n"));
  CHECK(unknown.kind == IssueKind::UnknownAction);
  CHECK(unknown.step == 2);
  CHECK_THAT(unknown.message, Catch::Contains("no action 'sweap' (did you mean 'sweep'?)"));

  const auto arity = only_issue(run("(go r1 a)\n"));
  CHECK(arity.kind == IssueKind::WrongArity);
  CHECK_THAT(
      arity.message,
      Catch::Contains("has 2 arguments, but go takes 3: (go ?r - robot ?from - room ?to - room)"));

  const auto object = only_issue(run("(go r1 a kitchen)\n"));
  CHECK(object.kind == IssueKind::UnknownObject);
  CHECK_THAT(object.message, Catch::Contains("argument 3 (?to) is 'kitchen'"));
  const auto typo = only_issue(run("(go r1 a hal)\n"));
  CHECK_THAT(typo.message, Catch::EndsWith("(did you mean 'hall'?)"));

  const auto type = only_issue(run("(go b1 a b)\n"));
  CHECK(type.kind == IssueKind::WrongType);
  CHECK_THAT(
      type.message,
      Catch::Contains("argument 1 is b1, of type box, but parameter ?r of go needs type robot"));

  // A heavy box is a box: the subtype fits a box parameter.
  const auto heavy =
      run("(go r1 a hall)\n(go r1 hall c)\n(push r1 h1 c)\n", with_goal("(not (in h1 c))").c_str());
  INFO(heavy.to_text());
  CHECK(heavy.valid);
  CHECK(heavy.cost == 6);
}

TEST_CASE("a cost term without a value in :init is reported", "[validate][semantics]") {
  const auto issue = only_issue(run("(go r1 a b)\n(go r1 b hall)\n"));
  CHECK(issue.kind == IssueKind::BadCost);
  CHECK(issue.step == 2);
  CHECK(issue.reasons == std::vector<std::string>{"(distance b hall) has no value in :init"});
}

TEST_CASE("goal and cost are both checked at the end", "[validate][semantics]") {
  const auto report = run("(go r1 a b)\n; cost = 4\n");
  CHECK_FALSE(report.valid);
  CHECK(report.steps_executed == 1);
  REQUIRE(report.issues.size() == 2);
  CHECK(report.issues[0].kind == IssueKind::GoalNotReached);
  CHECK(report.issues[0].reasons ==
        std::vector<std::string>{"(marked a) is false", "(at r1 hall) is false (true: (at r1 b))"});
  CHECK(report.issues[1].kind == IssueKind::CostMismatch);
  CHECK_THAT(report.issues[1].message, Catch::Contains("states cost 4, but the plan costs 3"));
  // After a failing step nothing else is checked: its successor state is undefined.
  const auto stopped = run("(go r1 a d)\n(go r1 a b)\n; cost = 99\n");
  CHECK(stopped.issues.size() == 1);
  CHECK(stopped.steps_executed == 0);
}

TEST_CASE("without a metric every step costs 1; an empty plan is valid when the goal holds",
          "[validate][semantics]") {
  std::string problem =
      mars::test::replace_once(mars::test::kAdlProblem, "(:metric minimize (total-cost))", "");
  const auto report = run("(go r1 a b)\n(go r1 b a)\n; cost = 2 (unit cost)\n", problem.c_str());
  CHECK(report.unit_cost);
  CHECK(report.cost == 2);
  CHECK(report.issues.size() == 1);  // the goal
  CHECK(run("", with_goal("(marked c)").c_str()).valid);
  const auto empty = run("", with_goal("(marked a)").c_str());
  REQUIRE(empty.issues.size() == 1);
  CHECK_THAT(empty.issues[0].message, Catch::Contains("initial state (the plan is empty)"));
}

TEST_CASE("a malformed plan text throws a located InputError", "[validate][semantics]") {
  auto task = adl_task();
  CHECK_THROWS_AS(validate_plan_text(task.domain, task.problem, "(go r1 a b\n", "t.plan"),
                  InputError);
}

TEST_CASE("a path from another state: the problem's init replaced by that state",
          "[validate][semantics]") {
  auto task = adl_task();
  // An observed state: the robot is already in the hall, b is lit, a is marked.
  task.problem.init.clear();
  for (const auto& [predicate, args] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"at", {"r1", "hall"}}, {"light", {"b"}}, {"marked", {"a"}}}) {
    pddl::Atom atom;
    atom.predicate = predicate;
    for (const auto& a : args) atom.args.push_back({pddl::Term::Kind::Constant, a, {}});
    task.problem.init.push_back(atom);
  }
  CHECK(validate_plan_text(task.domain, task.problem, "", "repair.plan")
            .valid);  // goal already holds
  const auto report =
      validate_plan_text(task.domain, task.problem, "(go r1 a hall)\n", "repair.plan");
  REQUIRE(report.issues.size() == 1);
  CHECK(report.issues[0].reasons[0] == "(at r1 a) is false (true: (at r1 hall))");
}

TEST_CASE("plan.json: its \"cost\" is checked like the IPC trailer", "[validate][semantics]") {
  const std::string json = R"j({"format": "mars-plan", "version": 1, "cost": 4,
    "plan": [{"action": "(go r1 a hall)"}, {"action": "(go r1 hall a)"}, {"action": "(sweep r1 a)"},
             {"action": "(go r1 a hall)"}]})j";
  // The second go has no (distance hall a): the cost is undefined there.
  const auto undefined = run(json);
  REQUIRE(undefined.issues.size() == 1);
  CHECK(undefined.issues[0].kind == IssueKind::BadCost);
  CHECK(undefined.issues[0].step == 2);
  CHECK(undefined.issues[0].line == 0);  // plan.json steps have no line
  CHECK_THAT(undefined.issues[0].message, Catch::StartsWith("step 2: (go r1 hall a)"));

  const std::string priced = R"j({"format": "mars-plan", "version": 1, "cost": 4,
    "plan": [{"action": "(go r1 a b)"}, {"action": "(go r1 b a)"}, {"action": "(sweep r1 a)"},
             {"action": "(go r1 a hall)"}]})j";
  const auto report = run(priced);
  REQUIRE(report.issues.size() == 1);
  CHECK(report.issues[0].kind == IssueKind::CostMismatch);
  CHECK_THAT(report.issues[0].message, Catch::Contains("states cost 4, but the plan costs 9"));
}

TEST_CASE("negated exists and or name what makes them true", "[validate][semantics]") {
  // lock needs no box in the room and neither (marked ?x) nor (flag).
  CHECK(run("(lock a)\n", with_goal("(marked a)").c_str()).valid);
  const auto boxed = only_issue(run("(lock b)\n"));
  CHECK(boxed.reasons ==
        std::vector<std::string>{
            "(not (exists (?b - box) (in ?b b))) is false: (exists (?b - box) (in ?b b)) holds "
            "for ?b = b1"});
  const auto marked = only_issue(run("(lock c)\n"));
  CHECK(marked.reasons ==
        std::vector<std::string>{
            "(not (exists (?b - box) (in ?b c))) is false: (exists (?b - box) (in ?b c)) holds "
            "for ?b = h1",
            "(not (or (marked c) (flag))) is false: (marked c) is true"});
}
