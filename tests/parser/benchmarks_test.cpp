// Real PDDL: every benchmark domain/problem pair, the MA-PDDL benchmarks and the shipped
// domains/ + problems/ pairs must load (parse and pass every check).
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "parser/parser.h"
#include "parser/types.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;

namespace {

void expect_loads(const fs::path& domain, const fs::path& problem) {
  INFO(domain.string() << " " << problem.string());
  try {
    const pddl::ParsedTask task = pddl::load_task(domain.string(), problem.string());
    CHECK_FALSE(task.domain.name.empty());
    // Instantaneous or durative (domains/mars-temporal has only durative actions).
    CHECK_FALSE((task.domain.actions.empty() && task.domain.durative_actions.empty()));
    CHECK(task.problem.goal.has_value());
    const pddl::TypeTable types(task.domain, &task.problem);
    CHECK(types.all_objects().size() >= task.problem.objects.size() / 2);
  } catch (const Error& e) {
    FAIL_CHECK(e.what());
  }
}

}  // namespace

TEST_CASE("every benchmark domain/problem pair loads", "[parser][benchmarks]") {
  const auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder not found (set MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  CHECK(instances.size() >= 10);
  for (const auto& instance : instances) expect_loads(instance.domain, instance.problem);
}

TEST_CASE("the MA-PDDL benchmarks load", "[parser][benchmarks][ma]") {
  const auto root = test::benchmarks_dir();
  const fs::path ma = root ? root->parent_path() / "benchmarks-ma" : fs::path();
  if (!root || !fs::is_directory(ma)) {
    WARN("MA-PDDL benchmark folder not found next to the benchmarks: skipped");
    return;
  }
  int pairs = 0;
  for (const char* name : {"depot", "logistics00", "rovers", "satellites"}) {
    const fs::path dir = ma / name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& file : fs::directory_iterator(dir)) {
      const std::string stem = file.path().stem().string();
      if (stem.size() < 2 || stem[0] != 'p' || file.path().extension() != ".pddl") continue;
      expect_loads(dir / "domain.pddl", file.path());
      ++pairs;
    }
  }
  const fs::path factored = ma / "depot-factored-p01";
  if (fs::is_directory(factored)) {
    for (const auto& file : fs::directory_iterator(factored)) {
      const std::string name = file.path().filename().string();
      if (name.rfind("domain-", 0) != 0) continue;
      expect_loads(file.path(), factored / ("problem-" + name.substr(7)));
      ++pairs;
    }
  }
  CHECK(pairs > 0);
}

TEST_CASE("MA-PDDL agents and private blocks are read", "[parser][ma]") {
  const auto domain = pddl::parse_domain(R"(
    (define (domain ma) (:requirements :typing :multi-agent :unfactored-privacy)
      (:types truck place)
      (:predicates (at ?t - truck ?p - place)
                   (:private ?agent - truck (mine ?agent - truck ?p - place)))
      (:action go :agent ?a - truck :parameters (?from ?to - place)
        :precondition (and (at ?a ?from) (mine ?a ?to))
        :effect (and (not (at ?a ?from)) (at ?a ?to))))
  )",
                                         "ma.pddl");
  REQUIRE(domain.predicates.size() == 2);
  CHECK(domain.predicates[1].name == "mine");
  REQUIRE(domain.actions.size() == 1);
  REQUIRE(domain.actions[0].agent.has_value());
  CHECK(domain.actions[0].agent->name == "?a");
  CHECK(domain.actions[0].agent->types == std::vector<std::string>{"truck"});
  const auto problem = pddl::parse_problem(R"(
    (define (problem p) (:domain ma)
      (:objects t1 - truck (:private t1 secret - place) home - place)
      (:init (at t1 home)) (:goal (at t1 secret)))
  )",
                                           "p.pddl");
  REQUIRE(problem.objects.size() == 3);
  CHECK(problem.objects[1].name == "secret");
  CHECK(problem.objects[2].name == "home");
}

TEST_CASE("the shipped domains/ and problems/ pairs load", "[parser][shipped]") {
  const fs::path domains = test::source_dir() / "domains";
  const fs::path problems = test::source_dir() / "problems";
  int pairs = 0;
  if (fs::is_directory(domains)) {
    for (const auto& dir : fs::directory_iterator(domains)) {
      const fs::path domain = dir.path() / "domain.pddl";
      const fs::path problem_dir = problems / dir.path().filename();
      if (!fs::exists(domain) || !fs::is_directory(problem_dir)) continue;
      for (const auto& problem : fs::directory_iterator(problem_dir)) {
        if (problem.path().extension() != ".pddl") continue;
        expect_loads(domain, problem.path());
        ++pairs;
      }
    }
  }
  if (pairs == 0) WARN("no domains/<name>/domain.pddl with problems/<name>/*.pddl yet: skipped");
}
