// Translation: the variables one expects on the Mars domain and benchmark domains, the
// trivially unsolvable task, kept static predicates, and `mars translate` itself.
#include <algorithm>
#include <catch2/catch.hpp>

#include "core/error.h"
#include "sas/output_sas.h"
#include "sas_helpers.h"
#include "tests/support/test_support.h"

using namespace mars;
namespace fs = std::filesystem;

namespace {

std::optional<test::BenchmarkInstance> instance(const std::string& domain,
                                                const std::string& problem) {
  for (const auto& inst : test::benchmark_instances())
    if (inst.domain_name == domain && inst.problem_name == problem) return inst;
  return std::nullopt;
}

std::vector<std::string> atom_values(const sas::Variable& var) {
  std::vector<std::string> out;
  for (const std::string& v : var.values)
    if (v.rfind("Atom ", 0) == 0) out.push_back(v);
  return out;
}

}  // namespace

TEST_CASE("Mars domain: the rover's position is one variable over its waypoints",
          "[sas][translate]") {
  const fs::path src = test::source_dir();
  const fs::path domain = src / "domains/mars/domain.pddl",
                 problem = src / "problems/mars/paper.pddl";
  if (!fs::exists(domain) || !fs::exists(problem)) {
    WARN("domains/mars/domain.pddl or problems/mars/paper.pddl absent: skipped");
    return;
  }
  const sas::Task task = test::translate_files(domain, problem).task;
  const auto rover_vars = test::variables_with_values(task, {"Atom at(rover-a, "});
  REQUIRE(rover_vars.size() == 1);
  const auto values = atom_values(task.variables[rover_vars[0]]);
  CHECK(values.size() >= 2);
  // No other variable mentions the rover's position.
  for (int v = 0; v < task.num_variables(); ++v) {
    if (v == rover_vars[0]) continue;
    for (const std::string& value : task.variables[v].values)
      CHECK(value.find("at(rover-a,") == std::string::npos);
  }
  // The lander's position is a variable too (it is a fluent in this domain).
  CHECK(test::variables_with_values(task, {"Atom at-lander(lander-l, "}).size() == 1);
  // The store is empty or full: one variable with both values.
  const auto store = test::variables_with_values(task, {"Atom empty(", "Atom full("});
  REQUIRE(store.size() == 1);
  CHECK(atom_values(task.variables[store[0]]).size() == 2);
}

TEST_CASE("benchmark domains give the expected finite-domain variables",
          "[sas][translate][benchmarks]") {
  if (test::benchmark_instances().empty()) {
    WARN("benchmark folder absent: skipped");
    return;
  }
  SECTION("rovers: each rover's position is one variable over waypoints") {
    auto inst = instance("rovers", "p01");
    REQUIRE(inst);
    const sas::Task task = test::translate_files(inst->domain, inst->problem).task;
    const auto vars = test::variables_with_values(task, {"Atom at(rover0, "});
    REQUIRE(vars.size() == 1);
    CHECK(atom_values(task.variables[vars[0]]).size() >= 3);
  }
  SECTION("gripper: each ball's room is a variable, each gripper holds one ball or is free") {
    auto inst = instance("gripper", "p01");
    REQUIRE(inst);
    const sas::Task task = test::translate_files(inst->domain, inst->problem).task;
    for (const char* ball : {"ball1", "ball2", "ball3", "ball4"}) {
      const auto vars = test::variables_with_values(task, {std::string("Atom at(") + ball + ", "});
      REQUIRE(vars.size() == 1);
      CHECK(atom_values(task.variables[vars[0]]) ==
            std::vector<std::string>{std::string("Atom at(") + ball + ", rooma)",
                                     std::string("Atom at(") + ball + ", roomb)"});
    }
    const auto left = test::variables_with_values(task, {"Atom carry(", "Atom free(left)"});
    REQUIRE(left.size() >= 1);
    const auto robby = test::variables_with_values(task, {"Atom at-robby("});
    REQUIRE(robby.size() == 1);
    CHECK(atom_values(task.variables[robby[0]]).size() == 2);
  }
  SECTION("blocks: what a block is on is one variable (on other blocks, table, or held)") {
    auto inst = instance("blocks", "p01");
    REQUIRE(inst);
    const sas::Task task = test::translate_files(inst->domain, inst->problem).task;
    int found = 0;
    for (int v = 0; v < task.num_variables(); ++v) {
      const auto values = atom_values(task.variables[v]);
      if (values.empty() || values[0].rfind("Atom holding(", 0) != 0) continue;
      // "Atom holding(a)" then on(a, *) and ontable(a) of the same block
      const std::string block = values[0].substr(13, values[0].size() - 14);
      bool same_block = true;
      int ons = 0;
      for (const std::string& value : values) {
        if (value.rfind("Atom on(" + block + ", ", 0) == 0)
          ++ons;
        else if (value != "Atom holding(" + block + ")" && value != "Atom ontable(" + block + ")")
          same_block = false;
      }
      if (same_block && ons >= 1) ++found;
    }
    CHECK(found >= 3);
  }
  SECTION("logistics: a package is at a location or in a vehicle, one variable") {
    auto inst = instance("logistics00", "p01");
    REQUIRE(inst);
    const sas::Task task = test::translate_files(inst->domain, inst->problem).task;
    int package_vars = 0;
    for (int v = 0; v < task.num_variables(); ++v) {
      const auto values = atom_values(task.variables[v]);
      bool at = false, in = false;
      for (const std::string& value : values) {
        at = at || value.rfind("Atom at(", 0) == 0;
        in = in || value.rfind("Atom in(", 0) == 0;
      }
      if (at && in) ++package_vars;
    }
    CHECK(package_vars >= 1);
  }
}

TEST_CASE("every atom is in exactly one variable and the task validates",
          "[sas][translate][benchmarks]") {
  auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder absent: skipped");
    return;
  }
  for (const auto& inst : instances) {
    if (inst.problem_name != "p02") continue;
    INFO(inst.domain_name << " " << inst.problem_name);
    const sas::Task task = test::translate_files(inst.domain, inst.problem).task;
    sas::validate(task);
    std::vector<std::string> atoms;
    for (const auto& var : task.variables) {
      int none = 0;
      for (const std::string& value : var.values) {
        if (value.rfind("Atom ", 0) == 0)
          atoms.push_back(value);
        else if (value == "<none of those>")
          ++none;
        else
          CHECK(value.rfind("NegatedAtom ", 0) == 0);
      }
      CHECK(none <= 1);
    }
    std::sort(atoms.begin(), atoms.end());
    CHECK(std::adjacent_find(atoms.begin(), atoms.end()) == atoms.end());
  }
}

TEST_CASE("an unreachable goal gives FD's trivially unsolvable task", "[sas][translate]") {
  test::TempDir dir;
  test::write_text(dir / "d.pddl",
                   "(define (domain d) (:predicates (p) (q) (r))"
                   " (:action a :parameters () :precondition (p) :effect (q)))");
  test::write_text(dir / "p.pddl", "(define (problem x) (:domain d) (:init (p)) (:goal (r)))");
  const sas::TranslationResult result = test::translate_files(dir / "d.pddl", dir / "p.pddl");
  CHECK(result.proven_unsolvable);
  REQUIRE(result.task.num_variables() == 1);
  CHECK(result.task.variables[0].values ==
        std::vector<std::string>{"Atom dummy(val1)", "Atom dummy(val2)"});
  CHECK(result.task.goal == std::vector<sas::Fact>{{0, 1}});
  CHECK(result.task.operators.empty());
}

TEST_CASE("costs, negative preconditions, conditional effects and quantifiers",
          "[sas][translate]") {
  test::TempDir dir;
  test::write_text(dir / "d.pddl", R"(
(define (domain t) (:requirements :adl :action-costs)
  (:types room ball)
  (:predicates (at ?b - ball ?r - room) (lit ?r - room) (door ?a - room ?b - room) (robot ?r - room))
  (:functions (total-cost) - number (dist ?a - room ?b - room) - number)
  (:action go :parameters (?a - room ?b - room)
    :precondition (and (robot ?a) (door ?a ?b) (not (= ?a ?b)))
    :effect (and (not (robot ?a)) (robot ?b) (increase (total-cost) (dist ?a ?b))))
  (:action light :parameters (?r - room)
    :precondition (and (robot ?r) (not (lit ?r)))
    :effect (and (lit ?r) (forall (?b - ball) (when (at ?b ?r) (not (at ?b ?r)))) (increase (total-cost) 2)))
  (:action check :parameters ()
    :precondition (forall (?r - room) (or (lit ?r) (not (robot ?r))))
    :effect (and)))
)");
  test::write_text(dir / "p.pddl", R"(
(define (problem t1) (:domain t) (:objects r1 r2 - room b1 - ball)
  (:init (robot r1) (door r1 r2) (door r2 r1) (at b1 r2) (= (dist r1 r2) 5) (= (dist r2 r1) 7) (= (total-cost) 0))
  (:goal (and (lit r2) (not (at b1 r2))))
  (:metric minimize (total-cost)))
)");
  const sas::TranslationResult result = test::translate_files(dir / "d.pddl", dir / "p.pddl");
  const sas::Task& task = result.task;
  CHECK_FALSE(result.proven_unsolvable);
  CHECK(task.use_metric);
  std::map<std::string, int> cost;
  for (const auto& op : task.operators) cost[op.name] = op.cost;
  CHECK(cost["go r1 r2"] == 5);
  CHECK(cost["go r2 r1"] == 7);
  CHECK(cost["light r2"] == 2);
  CHECK(cost.count("go r1 r1") == 0);
  // light r2 deletes (at b1 r2) under the condition that it holds: an effect condition or
  // a no-op-free effect on a binary variable.
  bool found = false;
  for (const auto& op : task.operators)
    if (op.name == "light r2") found = op.effects.size() == 2;
  CHECK(found);
  // Static atoms compiled away are listed.
  CHECK(std::find(task.static_atoms.begin(), task.static_atoms.end(), "(door r1 r2)") !=
        task.static_atoms.end());
}

TEST_CASE("keep_static_predicates keeps a predicate as state variables through relevance",
          "[sas][translate][benchmarks]") {
  const fs::path src = test::source_dir();
  auto inst = instance("rovers", "p01");
  if (!inst) {
    WARN("benchmark folder absent: skipped");
    return;
  }
  const sas::Task plain = test::translate_files(inst->domain, inst->problem).task;
  CHECK(test::variables_with_values(plain, {"Atom can_traverse("}).empty());
  sas::TranslateOptions options;
  options.keep_static_predicates = {"can_traverse"};
  const sas::TranslationResult kept = test::translate_files(inst->domain, inst->problem, options);
  const auto vars = test::variables_with_values(kept.task, {"Atom can_traverse("});
  CHECK(vars.size() >= 4);
  // Operators now mention them in their preconditions.
  bool mentioned = false;
  for (const auto& op : kept.task.operators)
    for (const auto& pre : op.preconditions)
      mentioned = mentioned || std::find(vars.begin(), vars.end(), pre.var) != vars.end();
  CHECK(mentioned);
  CHECK(kept.task.num_operators() == plain.num_operators());
  for (const std::string& atom : kept.task.static_atoms)
    CHECK(atom.rfind("(can_traverse ", 0) != 0);
  CHECK_THROWS_AS(
      [&] {
        sas::TranslateOptions bad;
        bad.keep_static_predicates = {"no-such-predicate"};
        test::translate_files(inst->domain, inst->problem, bad);
      }(),
      UsageError);
}

TEST_CASE("mars translate writes output.sas to stdout or atomically to -o",
          "[sas][cli][benchmarks]") {
  auto inst = instance("gripper", "p01");
  if (!inst) {
    WARN("benchmark folder absent: skipped");
    return;
  }
  auto out = test::run_mars({"translate", inst->domain.string(), inst->problem.string()});
  REQUIRE(out.exit_code == 0);
  CHECK(out.out.rfind("begin_version\n3\nend_version\n", 0) == 0);
  CHECK_THAT(out.err, Catch::Contains("variables"));
  CHECK_THAT(out.err, Catch::Contains("operators"));
  CHECK_THAT(out.err, Catch::Contains("mutex groups"));
  const sas::Task task = sas::read_output_sas(out.out, "stdout");
  CHECK(task.num_operators() == 34);
  CHECK(task.num_variables() == 7);
  test::TempDir dir;
  auto file = test::run_mars({"translate", inst->domain.string(), inst->problem.string(), "-o",
                              (dir / "out.sas").string()});
  CHECK(file.exit_code == 0);
  CHECK(file.out.empty());
  CHECK(test::read_text(dir / "out.sas") == out.out);
  auto help = test::run_mars({"translate", "--help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("Example"));
  test::write_text(dir / "bad.pddl", "(define (problem");
  auto bad = test::run_mars({"translate", inst->domain.string(), (dir / "bad.pddl").string(), "-o",
                             (dir / "never.sas").string()});
  CHECK(bad.exit_code == 31);
  CHECK(!fs::exists(dir / "never.sas"));
}
