// Observed states from JSON and PDDL: mapping onto variables, and errors that name the
// atom or key.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "reactive/observation/observation.h"
#include "tests/reactive/paper_task.h"

using namespace mars;
using namespace mars::reactive;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<int> from_json(const sas::Task& task, const std::string& text) {
  const ObservationReader reader(task, {});
  return reader.read(atoms_from_state_json(nlohmann::json::parse(text), "s.json"), "s.json").state;
}

}  // namespace

TEST_CASE("normalize_atom", "[reactive][state]") {
  CHECK(normalize_atom("(At  Rover-A w3 )") == "(at rover-a w3)");
  CHECK(normalize_atom("(p)") == "(p)");
  CHECK(normalize_atom("at rover w3") == "");
  CHECK(normalize_atom("(at (rover) w3)") == "");
  CHECK(normalize_atom("(at r w) (x)") == "");
}

TEST_CASE("a JSON state maps onto the variables, defaults fill the rest", "[reactive][state]") {
  const sas::Task task = test::paper_task();
  const std::string initial = R"J({"facts": ["(at rover-a w2)", "(at-lander lander-l w2)",
      "(path w1 w2)", "(path w2 w1)", "(path w1 w3)", "(path w3 w1)", "(path w2 w3)",
      "(path w3 w2)", "(empty rover-a-store)", "(rock-at w1)", "(visible w1 w2)"]})J";
  CHECK(from_json(task, initial) == task.initial_state);
  // A left-out binary atom is false.
  const std::vector<int> blocked = from_json(task, R"J({"facts": ["(at rover-a w2)",
      "(at-lander lander-l w2)", "(path w1 w2)", "(path w1 w3)", "(path w3 w1)",
      "(path w2 w3)", "(path w3 w2)", "(empty rover-a-store)", "(rock-at w1)"]})J");
  CHECK(blocked == test::with_atoms(task, task.initial_state, {"(not (path w2 w1))"}));
}

TEST_CASE("bad JSON states name the atom or key", "[reactive][state]") {
  const sas::Task task = test::paper_task();
  CHECK_THAT(error_of([&] { from_json(task, R"J({"facts": ["(at rover-a w9)"]})J"); }),
             Catch::Contains("facts[0]") && Catch::Contains("(at rover-a w9)"));
  CHECK_THAT(
      error_of([&] {
        from_json(
            task,
            R"J({"facts": ["(at rover-a w2)", "(at-lander lander-l w2)", "(at rover-a w1)"]})J");
      }),
      Catch::Contains("facts[2]") && Catch::Contains("two values") &&
          Catch::Contains("(at rover-a w2)"));
  CHECK_THAT(error_of([&] { from_json(task, R"J({"fact": []})J"); }), Catch::Contains("'fact'"));
  CHECK_THAT(error_of([&] { from_json(task, R"J({"facts": [3]})J"); }),
             Catch::Contains("facts[0]"));
  CHECK_THAT(error_of([&] { from_json(task, R"J([1, 2])J"); }), Catch::Contains("(root)"));
  CHECK_THAT(error_of([&] { from_json(task, R"J({"facts": ["(not (rock-at w1))"]})J"); }),
             Catch::Contains("facts[0]"));
}

TEST_CASE("a PDDL :init list gives the same state; errors carry line and column",
          "[reactive][state]") {
  const sas::Task task = test::paper_task();
  const ObservationReader reader(task, {});
  const std::string text =
      "; observed\n(:init (at rover-a w2) (at-lander lander-l w2)\n"
      "  (path w1 w2) (path w2 w1) (path w1 w3) (path w3 w1) (path w2 w3) (path w3 w2)\n"
      "  (empty rover-a-store) (rock-at w1) (landing-site w2))\n";
  CHECK(reader.read(atoms_from_pddl(text, "s.pddl"), "s.pddl").state == task.initial_state);
  const std::string bad = "(:init (at rover-a w2)\n   (at-lander lander-l w7))";
  CHECK_THAT(error_of([&] { reader.read(atoms_from_pddl(bad, "s.pddl"), "s.pddl"); }),
             Catch::Contains("s.pddl:2:4") && Catch::Contains("(at-lander lander-l w7)"));
  CHECK_THAT(error_of([&] { atoms_from_pddl("(:init (at (r) w))", "s.pddl"); }),
             Catch::Contains("s.pddl:1:"));
}

TEST_CASE("a variable with none of its values is outside the task, not bad input",
          "[reactive][state]") {
  const sas::Task task = test::paper_task();
  const ObservationReader reader(task, {});
  const Observation o = reader.read(
      atoms_from_state_json(nlohmann::json::parse(R"J({"facts": ["(at-lander lander-l w2)"]})J"),
                            "s.json"),
      "s.json");
  REQUIRE(o.outside());
  CHECK_THAT(o.inexpressible[0], Catch::Contains("(at rover-a w1)") && Catch::Contains("none of"));
}

TEST_CASE("a PDDL problem's numeric values are skipped", "[reactive][state]") {
  const ObservedAtoms atoms =
      atoms_from_pddl("(:init (at r w) (= (total-cost) 0) (= (road-length a b) 7))", "p.pddl");
  REQUIRE(atoms.true_atoms.size() == 1);
  CHECK(atoms.true_atoms[0].text == "(at r w)");
}

TEST_CASE("false atoms are read from the \"false\" key", "[reactive][state]") {
  const sas::Task task = test::paper_task();
  const ObservationReader reader(task, {});
  const std::string initial = R"J({"facts": ["(at rover-a w2)", "(at-lander lander-l w2)",
      "(path w1 w2)", "(path w2 w1)", "(empty rover-a-store)", "(rock-at w1)"],
      "false": ["(path w3 w1)"]})J";
  const ObservedAtoms atoms = atoms_from_state_json(nlohmann::json::parse(initial), "s.json");
  CHECK(atoms.false_atoms.size() == 1);
  CHECK_THAT(error_of([&] {
               reader.read(atoms_from_state_json(
                               nlohmann::json::parse(
                                   R"J({"facts": ["(path w3 w1)"], "false": ["(path w3 w1)"]})J"),
                               "s.json"),
                           "s.json");
             }),
             Catch::Contains("both true and false"));
}
