// The temporal validator (validate/temporal.h) on the shipped temporal Mars domain, on small
// domains that show each rule (VAL's semantics: happenings, mutexes, the open interval of an
// over-all condition, durations to within epsilon), on matchcellar's required concurrency,
// and through `mars validate`. Agreement with VAL itself is measured by
// bench/validate_temporal.py (VAL is not needed here).
#include "validate/temporal.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "helpers.h"
#include "validate/report_json.h"

using namespace mars;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const char* kPaperPlan =
    "0.000: (navigate rover-a w2 w1) [5.000]\n"
    "5.001: (sample-rock rover-a rover-a-store w1) [8.000]\n"
    "13.002: (communicate-rock-data rover-a lander-l w1 w1 w2) [3.000]\n";

pddl::ParsedTask mars_temporal() {
  const fs::path src = test::source_dir();
  return pddl::load_task((src / "domains/mars-temporal/domain.pddl").string(),
                         (src / "problems/mars-temporal/paper.pddl").string());
}

validate::ValidationReport check(const pddl::ParsedTask& task, const std::string& plan,
                                 double epsilon = 0.001) {
  return validate::validate_plan_text(task.domain, task.problem, plan, "t.plan", epsilon);
}

// Two switches and a lamp: `hold` needs p over all; `flip` takes p away at its start,
// `grab` needs p at its start and takes it; `look` only reads p; `done` at the end.
const char* kSwitches = R"(
(define (domain switches)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q) (done) (seen))
  (:durative-action hold :parameters () :duration (= ?duration 10)
    :condition (over all (p)) :effect (at end (done)))
  (:durative-action flip :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (and (at start (not (p))) (at end (q))))
  (:durative-action grab :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (at start (not (p))))
  (:durative-action look :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (at end (seen)))
  (:action restore :parameters () :precondition (q) :effect (p)))
)";

validate::ValidationReport switches(const std::string& plan, const std::string& goal = "(done)") {
  const pddl::ParsedTask task = pddl::load_task_text(
      kSwitches, "switches.pddl",
      "(define (problem s) (:domain switches) (:init (p)) (:goal " + goal + "))", "s.pddl");
  return check(task, plan);
}

const validate::ValidationIssue& only_issue(const validate::ValidationReport& r) {
  INFO(r.to_text());
  REQUIRE_FALSE(r.valid);
  REQUIRE(r.issues.size() == 1);
  return r.issues[0];
}

}  // namespace

TEST_CASE("the paper's plan with time is valid, its makespan reported", "[validate][temporal]") {
  const auto task = mars_temporal();
  const auto r = check(task, kPaperPlan);
  INFO(r.to_text());
  CHECK(r.valid);
  CHECK(r.temporal);
  CHECK(r.plan_length == 3);
  CHECK(r.steps_executed == 3);
  CHECK(r.makespan == Approx(16.002));
  CHECK(r.to_text() == "valid, 3 steps, makespan 16.002");
  const nlohmann::json json = validate::report_to_json(r);
  CHECK(json["temporal"] == true);
  CHECK(json["makespan"].get<double>() == Approx(16.002));
  CHECK(json["epsilon"].get<double>() == 0.001);
  CHECK(json["failure_time"].is_null());
  CHECK(json["valid"] == true);
}

TEST_CASE("a start at its supporter's end reads the state before it: not applicable",
          "[validate][temporal]") {
  const auto task = mars_temporal();
  const auto r = check(task, test::replace_once(kPaperPlan, "5.001:", "5.000:"));
  const auto& issue = only_issue(r);
  CHECK(issue.kind == validate::IssueKind::NotApplicable);
  CHECK(issue.step == 2);
  CHECK(issue.line == 2);
  REQUIRE(issue.time);
  CHECK(*issue.time == 5.0);
  CHECK_THAT(issue.message, Contains("cannot start at 5.000: its at-start condition is false"));
  CHECK(test::has_reason(issue, "(at rover-a w1) is false"));
  CHECK_THAT(r.to_text(), Contains("not valid: at 5.000: step 2 (line 2)"));
  CHECK(validate::report_to_json(r)["failure_time"] == 5.0);
  // Within a tenth of epsilon it is the same happening; just past it, the next one.
  CHECK_FALSE(check(task, test::replace_once(kPaperPlan, "5.001:", "5.0000999:")).valid);
  CHECK(check(task, test::replace_once(kPaperPlan, "5.001:", "5.0002:")).valid);
  // epsilon 0.01: 5.001 is within 0.001 of 5.000, one happening.
  CHECK_FALSE(check(task, kPaperPlan, 0.01).valid);
}

TEST_CASE("durations must be the domain's to within epsilon", "[validate][temporal]") {
  const auto task = mars_temporal();
  const auto shorter = check(task, test::replace_once(kPaperPlan, "[5.000]", "[4.000]"));
  const auto& issue = only_issue(shorter);
  CHECK(issue.kind == validate::IssueKind::BadDuration);
  CHECK(issue.step == 1);
  CHECK(*issue.time == 0.0);
  CHECK_THAT(issue.message,
             Contains("has duration 4.000, but its duration is (/ (distance w2 w1) (speed "
                      "rover-a)) = 5.000"));
  CHECK(check(task, test::replace_once(kPaperPlan, "[5.000]", "[5.0009]")).valid);
  CHECK_FALSE(check(task, test::replace_once(kPaperPlan, "[5.000]", "[5.0011]")).valid);
  const auto none = check(task, test::replace_once(kPaperPlan, " [5.000]", ""));
  CHECK(only_issue(none).kind == validate::IssueKind::BadDuration);
  CHECK_THAT(only_issue(none).message, Contains("has no duration"));
}

TEST_CASE("an over-all condition holds over the open interval of its action",
          "[validate][temporal]") {
  // flip takes p away at 3 while hold (0 to 10) needs it.
  const auto broken = switches("0: (hold) [10]\n3: (flip) [1]\n");
  const auto& issue = only_issue(broken);
  CHECK(issue.kind == validate::IssueKind::InvariantFalse);
  CHECK(issue.step == 1);
  CHECK(*issue.time == 3.0);
  CHECK_THAT(issue.message, Contains("the over-all condition of (hold) (running from 0.000 to "
                                     "10.000) is false after the happening at 3.000"));
  CHECK(test::has_reason(issue, "(p) is false"));
  // At hold's own end the interval is over: flip may take p then (and at its start: flip
  // reads p at 10 while nothing else in that happening changes it).
  CHECK(switches("0: (hold) [10]\n10: (flip) [1]\n").valid);
  // Taken away and given back before the next happening is still a happening in between.
  CHECK_FALSE(switches("0: (hold) [10]\n3: (flip) [1]\n4.5: (restore)\n").valid);
}

TEST_CASE("actions of one happening must not interfere (mutex)", "[validate][temporal]") {
  // grab deletes p, which look requires, at the same time.
  const auto r = switches("0: (grab) [1]\n0: (look) [1]\n", "(seen)");
  const auto& issue = only_issue(r);
  CHECK(issue.kind == validate::IssueKind::Mutex);
  CHECK(*issue.time == 0.0);
  CHECK_THAT(issue.message, Contains("interfere"));
  CHECK_THAT(issue.message, Contains("the start of (grab) (step 1)"));
  CHECK_THAT(issue.message, Contains("deletes (p)"));
  // Reading the same atom together is fine; so is one epsilon apart, in either order
  // (look then grab: p still holds when look starts).
  CHECK(switches("0: (look) [1]\n0: (hold) [10]\n", "(and (seen) (done))").valid);
  CHECK(switches("0: (look) [1]\n0.001: (grab) [1]\n", "(seen)").valid);
  CHECK_FALSE(switches("0.001: (look) [1]\n0: (grab) [1]\n", "(seen)").valid);
}

TEST_CASE("the goal at the end, instantaneous actions beside durative ones",
          "[validate][temporal]") {
  const auto unreached = switches("0: (look) [1]\n");
  const auto& issue = only_issue(unreached);
  CHECK(issue.kind == validate::IssueKind::GoalNotReached);
  CHECK(*issue.time == 1.0);
  CHECK_THAT(issue.message, Contains("the goal does not hold at the end of the plan (1.000)"));
  CHECK(test::has_reason(issue, "(done) is false"));
  // flip (0-1) takes p, restore (instantaneous, at 2) gives it back from q, hold needs it.
  const auto r = switches("0: (flip) [1]\n2: (restore)\n2.001: (hold) [10]\n");
  INFO(r.to_text());
  CHECK(r.valid);
  CHECK(r.makespan == Approx(12.001));
  CHECK(r.steps_executed == 3);
  // Steps without times get 1, 2, ... as VAL gives them.
  CHECK_FALSE(switches("(hold) [10]\n(flip) [1]\n").valid);
  // Unknown actions and wrong arguments are refused before anything runs.
  CHECK(only_issue(switches("0: (hodl) [10]\n")).kind == validate::IssueKind::UnknownAction);
  CHECK_THAT(only_issue(switches("0: (hodl) [10]\n")).message, Contains("did you mean 'hold'"));
  CHECK(only_issue(switches("0: (hold x) [10]\n")).kind == validate::IssueKind::WrongArity);
}

TEST_CASE("plan.json with temporal steps, and its makespan", "[validate][temporal]") {
  const auto task = mars_temporal();
  nlohmann::json plan = {
      {"format", "mars-plan"},
      {"version", 1},
      {"temporal", true},
      {"makespan", 16.002},
      {"epsilon", 0.001},
      {"plan",
       {{{"step", 0}, {"action", "(navigate rover-a w2 w1)"}, {"start", 0.0}, {"duration", 5.0}},
        {{"step", 1},
         {"action", "(sample-rock rover-a rover-a-store w1)"},
         {"start", 5.001},
         {"duration", 8.0}},
        {{"step", 2},
         {"action", "(communicate-rock-data rover-a lander-l w1 w1 w2)"},
         {"start", 13.002},
         {"duration", 3.0}}}}};
  const auto r = check(task, plan.dump());
  INFO(r.to_text());
  CHECK(r.valid);
  CHECK(r.reported_makespan == Approx(16.002));
  plan["makespan"] = 15.0;
  const auto wrong = check(task, plan.dump());
  CHECK(only_issue(wrong).kind == validate::IssueKind::MakespanMismatch);
  CHECK_THAT(only_issue(wrong).message, Contains("states makespan 15.000"));
  plan["plan"][1]["start"] = "soon";
  CHECK_THROWS_AS(check(task, plan.dump()), InputError);
}

TEST_CASE("matchcellar: a fuse is mended while a match burns", "[validate][temporal][benchmarks]") {
  const auto root = test::temporal_benchmarks_dir();
  if (!root) {
    WARN("benchmarks-temporal not found beside the benchmark folder: skipped");
    return;
  }
  const auto task = pddl::load_task((*root / "matchcellar/domain.pddl").string(),
                                    (*root / "matchcellar/p01.pddl").string());
  // POPF's plan for p01 (VAL: valid, 12.006).
  const std::string plan =
      "0.000: (light_match match0) [5.000]\n"
      "0.001: (mend_fuse fuse0 match0) [2.000]\n"
      "2.002: (mend_fuse fuse1 match0) [2.000]\n"
      "3.004: (light_match match1) [5.000]\n"
      "4.003: (mend_fuse fuse2 match1) [2.000]\n"
      "6.004: (mend_fuse fuse3 match1) [2.000]\n"
      "7.006: (light_match match2) [5.000]\n"
      "8.005: (mend_fuse fuse4 match2) [2.000]\n"
      "10.006: (mend_fuse fuse5 match2) [2.000]\n";
  const auto r = check(task, plan);
  INFO(r.to_text());
  CHECK(r.valid);
  CHECK(r.makespan == Approx(12.006));
  // Mending a fuse until after match0 burns out at 5.000: its light is gone over all.
  const auto late = check(task,
                          "0.000: (light_match match0) [5.000]\n"
                          "3.500: (mend_fuse fuse0 match0) [2.000]\n");
  const auto& issue = only_issue(late);
  CHECK(issue.kind == validate::IssueKind::InvariantFalse);
  CHECK(*issue.time == 5.0);
  CHECK(test::has_reason(issue, "(light match0) is false"));
}

TEST_CASE("mars validate on a temporal plan: text, JSON and --epsilon",
          "[validate][temporal][cli]") {
  const fs::path src = test::source_dir();
  test::TempDir dir;
  test::write_text(dir / "paper.plan", kPaperPlan);
  const std::vector<std::string> base{
      "validate", (src / "domains/mars-temporal/domain.pddl").string(),
      (src / "problems/mars-temporal/paper.pddl").string(), (dir / "paper.plan").string()};
  const auto ok = test::run_mars(base);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out == "valid, 3 steps, makespan 16.002\n");
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_mars(args);
  };
  const auto wide = with({"--epsilon", "0.01", "--json"});
  CHECK(wide.exit_code == 1);
  const nlohmann::json report = nlohmann::json::parse(wide.out);
  CHECK(report["valid"] == false);
  CHECK(report["epsilon"] == 0.01);
  CHECK(report["failure_time"] == 5.0);
  CHECK(report["issues"][0]["kind"] == "not-applicable");
  CHECK(report["issues"][0]["time"] == 5.0);
  CHECK(with({"--epsilon", "0"}).exit_code == 36);
  CHECK(with({"--epsilon", "-1"}).exit_code == 36);
}
