// PDDL 2.1 durative actions as the parser reads them: the duration, the conditions and
// effects split by their time (forall and when pushed inside), :fluents with static
// functions only, the total-time metric, the tms quirk, and the real temporal benchmarks.
// What is refused is in tests/data/bad (uns-duration-*, uns-continuous-effect, ...).
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::pddl;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const char* kRover =
    "(define (domain rover)\n"
    "  (:requirements :typing :durative-actions :numeric-fluents :conditional-effects)\n"
    "  (:types rover waypoint)\n"
    "  (:predicates (at ?r - rover ?w - waypoint) (path ?a ?b - waypoint) (seen ?w - waypoint)\n"
    "               (available ?r - rover))\n"
    "  (:functions (distance ?a ?b - waypoint) (speed ?r - rover))\n"
    "  (:durative-action navigate\n"
    "    :parameters (?r - rover ?from ?to - waypoint)\n"
    "    :duration (= ?duration (/ (distance ?from ?to) (speed ?r)))\n"
    "    :condition (and (at start (at ?r ?from)) (over all (path ?from ?to))\n"
    "                    (at start (available ?r)) (at end (available ?r)))\n"
    "    :effect (and (at start (not (at ?r ?from))) (at end (at ?r ?to))\n"
    "                 (forall (?w - waypoint) (when (at end (path ?to ?w)) (at end (seen ?w))))))\n"
    "  (:action wait :parameters (?r - rover) :precondition (available ?r) :effect (and)))\n";

std::vector<std::string> warnings_of(const std::string& domain, const std::string& problem) {
  const ParsedTask task = load_task_text(domain, "d.pddl", problem, "p.pddl");
  return task.warnings;
}

}  // namespace

TEST_CASE("a durative action: duration, timed conditions and effects", "[parser][temporal]") {
  const Domain d = parse_domain(kRover, "d.pddl");
  REQUIRE(d.actions.size() == 1);  // `wait`, instantaneous, beside it
  REQUIRE(d.durative_actions.size() == 1);
  const DurativeAction& a = d.durative_actions[0];
  CHECK(a.name == "navigate");
  CHECK(a.location.line == 7);
  REQUIRE(a.parameters.size() == 3);
  CHECK(a.duration_location.line == 9);
  CHECK(a.duration_location.column == 15);
  // (/ (distance ?from ?to) (speed ?r))
  REQUIRE(a.duration.kind == NumericExpr::Kind::Arithmetic);
  CHECK(a.duration.op == '/');
  REQUIRE(a.duration.operands.size() == 2);
  CHECK(a.duration.operands[0].kind == NumericExpr::Kind::Function);
  CHECK(a.duration.operands[0].function.predicate == "distance");
  CHECK(a.duration.operands[1].function.args.at(0).name == "?r");
  // Each part is an And of what holds then.
  REQUIRE(a.at_start.kind == Condition::Kind::And);
  REQUIRE(a.at_start.children.size() == 2);
  CHECK(a.at_start.children[0].atom.predicate == "at");
  CHECK(a.at_start.children[1].atom.predicate == "available");
  REQUIRE(a.over_all.children.size() == 1);
  CHECK(a.over_all.children[0].atom.predicate == "path");
  REQUIRE(a.at_end.children.size() == 1);
  CHECK(a.at_end.children[0].atom.predicate == "available");
  REQUIRE(a.start_effect.children.size() == 1);
  CHECK(a.start_effect.children[0].kind == Effect::Kind::Delete);
  // forall and when around a timed effect end up inside the at-end part.
  REQUIRE(a.end_effect.children.size() == 2);
  CHECK(a.end_effect.children[0].kind == Effect::Kind::Add);
  const Effect& forall = a.end_effect.children[1];
  REQUIRE(forall.kind == Effect::Kind::Forall);
  CHECK(forall.variables.at(0).name == "?w");
  REQUIRE(forall.children.size() == 1);
  const Effect& when = forall.children[0];
  REQUIRE(when.kind == Effect::Kind::When);
  CHECK(when.condition.at(0).atom.predicate == "path");
  CHECK(when.children.at(0).atom.predicate == "seen");
  // And it passes the checks (:numeric-fluents with functions only set in :init).
  CHECK(check_domain(d, kRover).empty());
}

TEST_CASE("forall around timed conditions, and an empty condition", "[parser][temporal]") {
  const std::string text =
      "(define (domain d) (:requirements :durative-actions :universal-preconditions)\n"
      "  (:predicates (p ?x) (q))\n"
      "  (:durative-action a :parameters () :duration (= ?duration 2.5)\n"
      "    :condition (forall (?x) (and (over all (p ?x)) (at end (q))))\n"
      "    :effect (at end (q)))\n"
      "  (:durative-action b :parameters () :duration (= ?duration (- 3 1))\n"
      "    :condition () :effect (and)))\n";
  const Domain d = parse_domain(text, "d.pddl");
  REQUIRE(d.durative_actions.size() == 2);
  const DurativeAction& a = d.durative_actions[0];
  CHECK(a.duration.kind == NumericExpr::Kind::Number);
  CHECK(a.duration.number == 2.5);
  CHECK(a.at_start.children.empty());
  REQUIRE(a.over_all.children.size() == 1);
  CHECK(a.over_all.children[0].kind == Condition::Kind::Forall);
  REQUIRE(a.at_end.children.size() == 1);
  CHECK(a.at_end.children[0].kind == Condition::Kind::Forall);
  const DurativeAction& b = d.durative_actions[1];
  CHECK(b.duration.op == '-');
  CHECK(b.at_start.children.empty());
  CHECK(b.end_effect.children.empty());
  CHECK(check_domain(d, text).empty());
}

TEST_CASE("':fluents' with static functions is read, the total-time metric too",
          "[parser][temporal]") {
  // As PlanSys2 writes its domains: :fluents and an empty :functions section.
  const std::string domain =
      "(define (domain simple) (:requirements :strips :typing :adl :fluents :durative-actions)\n"
      "  (:types robot room) (:predicates (robot_at ?r - robot ?ro - room))\n"
      "  (:functions )\n"
      "  (:durative-action move :parameters (?r - robot ?r1 ?r2 - room)\n"
      "    :duration ( = ?duration 5)\n"
      "    :condition (and (at start(robot_at ?r ?r1)))\n"
      "    :effect (and (at start(not(robot_at ?r ?r1))) (at end(robot_at ?r ?r2)))))\n";
  const std::string problem =
      "(define (problem p) (:domain simple) (:objects leia - robot a b - room)\n"
      "  (:init (robot_at leia a)) (:goal (robot_at leia b)) (:metric minimize (total-time)))\n";
  const ParsedTask task = load_task_text(domain, "d.pddl", problem, "p.pddl");
  CHECK(task.warnings.empty());
  REQUIRE(task.problem.metric);
  CHECK(is_total_time(task.problem.metric->expression));
}

TEST_CASE("a durative action without :durative-actions is read with a warning",
          "[parser][temporal]") {
  const auto warnings = warnings_of(
      "(define (domain d) (:requirements :strips) (:predicates (p))\n"
      "  (:durative-action a :parameters () :duration (= ?duration 1)\n"
      "    :condition (at start (p)) :effect (at end (not (p)))))\n",
      "(define (problem x) (:domain d) (:init (p)) (:goal (not (p))))\n");
  bool found = false;
  for (const std::string& w : warnings)
    found = found || w.find("requirement ':durative-actions' not declared") != std::string::npos;
  CHECK(found);
}

TEST_CASE("an object declared with two types is one object of both, with a warning",
          "[parser][temporal][lenient]") {
  // The IPC tms problems declare `kiln0 - kiln8` and `kiln0 - kiln20`.
  const std::string domain =
      "(define (domain tms) (:requirements :typing :durative-actions)\n"
      "  (:types kiln8 kiln20 - kiln) (:predicates (ready ?k - kiln))\n"
      "  (:durative-action fire8 :parameters (?k - kiln8) :duration (= ?duration 8)\n"
      "    :condition () :effect (at start (ready ?k)))\n"
      "  (:durative-action fire20 :parameters (?k - kiln20) :duration (= ?duration 20)\n"
      "    :condition () :effect (at start (ready ?k))))\n";
  const std::string problem =
      "(define (problem p) (:domain tms)\n"
      " (:objects\n"
      " kiln0 - kiln8\n"
      " kiln0 - kiln20)\n"
      " (:init) (:goal (ready kiln0)))\n";
  const ParsedTask task = load_task_text(domain, "d.pddl", problem, "p.pddl");
  REQUIRE(task.warnings.size() == 1);
  CHECK_THAT(task.warnings[0], Contains("p.pddl:4:2: object 'kiln0' declared again with type "
                                        "'kiln20' (first at 3:2 with type 'kiln8')"));
  bool noted = false;
  for (const std::string& l : task.leniencies)
    noted = noted || l.find("kiln0") != std::string::npos;
  CHECK(noted);
}

TEST_CASE("every temporal benchmark loads, and mars check counts its durative actions",
          "[parser][temporal][benchmarks]") {
  const auto instances = test::temporal_benchmark_instances();
  if (instances.empty()) {
    WARN(
        "benchmarks-temporal not found beside the benchmark folder (set MARS_BENCHMARKS_DIR): "
        "skipped");
    return;
  }
  // 16 IPC domains x 10 problems and the two PlanSys2 domains x 2.
  CHECK(instances.size() >= 164);
  int tms = 0;
  for (const auto& inst : instances) {
    INFO(inst.domain.string() << " " << inst.problem.string());
    try {
      const ParsedTask task = load_task(inst.domain.string(), inst.problem.string());
      CHECK_FALSE(task.domain.durative_actions.empty());
      if (inst.domain_name == "tms") {
        ++tms;
        REQUIRE(task.warnings.size() == 1);
        CHECK_THAT(task.warnings[0], Contains("object 'kiln0' declared again"));
      }
    } catch (const Error& e) {
      FAIL_CHECK(e.what());
    }
  }
  CHECK(tms == 10);
  const auto& rovers = *std::find_if(instances.begin(), instances.end(), [](const auto& i) {
    return i.domain_name == "rovers" && i.problem_name == "p01";
  });
  const auto out = test::run_mars({"check", rovers.domain.string(), rovers.problem.string()});
  CHECK(out.exit_code == 0);
  CHECK_THAT(out.out, Contains("actions: 0\n"));
  CHECK_THAT(out.out, Contains("durative actions: 9: navigate sample_soil sample_rock drop "
                               "calibrate take_image communicate_soil_data"));
  CHECK_THAT(out.out, Contains("metric: minimize (total-time)\n"));
  const auto json =
      test::run_mars({"check", rovers.domain.string(), rovers.problem.string(), "--json"});
  CHECK(json.exit_code == 0);
  CHECK_THAT(json.out, Contains("\"durative_actions\": [\n    \"navigate\","));
}

TEST_CASE("mars check on the temporal Mars domain; a classical domain prints no durative line",
          "[parser][temporal][shipped]") {
  const fs::path src = test::source_dir();
  const auto out = test::run_mars({"check", (src / "domains/mars-temporal/domain.pddl").string(),
                                   (src / "problems/mars-temporal/paper.pddl").string()});
  CHECK(out.exit_code == 0);
  CHECK_THAT(out.out,
             Contains("durative actions: 8: navigate sample-rock sample-soil drop "
                      "communicate-rock-data communicate-soil-data relocate block-path\n"));
  CHECK_THAT(out.out, Contains("functions: 5: distance speed sample-time transmit-time "
                               "relocation-time\n"));
  const auto classical = test::run_mars({"check", (src / "domains/mars/domain.pddl").string(),
                                         (src / "problems/mars/paper.pddl").string()});
  CHECK(classical.exit_code == 0);
  CHECK(classical.out.find("durative") == std::string::npos);
  const auto json = test::run_mars({"check", (src / "domains/mars/domain.pddl").string(),
                                    (src / "problems/mars/paper.pddl").string(), "--json"});
  CHECK(json.out.find("durative") == std::string::npos);
}
