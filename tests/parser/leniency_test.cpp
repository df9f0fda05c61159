// Fast Downward's leniencies: each construct is read as FD's translator reads it, and
// noted with its location (parser/leniencies.h). What FD refuses stays an error.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "parser/types.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::pddl;
using Catch::Matchers::Contains;

namespace {

std::vector<std::string> domain_leniencies(const std::string& text) {
  const Domain d = parse_domain(text, "d.pddl");
  std::vector<std::string> notes = d.leniencies;
  check_domain(d, text, &notes);
  return notes;
}

}  // namespace

TEST_CASE("a name directly followed by '?' is two tokens", "[parser][lenient]") {
  const std::string text =
      "(define (domain zeno)\n"
      "  (:predicates (aircraft?a) (at ?x ?c))\n"
      "  (:action fly :parameters (?a ?c1?c2)\n"
      "    :precondition (and (aircraft?a) (at ?a ?c1))\n"
      "    :effect (and (at?a?c2) (not (at ?a ?c1)))))\n";
  const Domain d = parse_domain(text, "d.pddl");
  REQUIRE(d.predicates.size() == 2);
  CHECK(d.predicates[0].name == "aircraft");
  REQUIRE(d.predicates[0].parameters.size() == 1);
  CHECK(d.predicates[0].parameters[0].name == "?a");
  const Action& fly = d.actions.at(0);
  REQUIRE(fly.parameters.size() == 3);
  CHECK(fly.parameters[1].name == "?c1");
  CHECK(fly.parameters[2].name == "?c2");
  CHECK(fly.parameters[2].location.column == 35);
  const Effect& at = fly.effect->children.at(0);
  CHECK(at.atom.predicate == "at");
  REQUIRE(at.atom.args.size() == 2);
  CHECK(at.atom.args[0].name == "?a");
  CHECK(at.atom.args[1].name == "?c2");
  CHECK(check_domain(d, text).empty());
  // Noted once, at the first place, with the count.
  REQUIRE(d.leniencies.size() == 1);
  CHECK(d.leniencies[0] ==
        "d.pddl:2:25: 'aircraft' directly followed by '?a' is read as two names, as Fast "
        "Downward reads it (5 times in this file)");
}

TEST_CASE("a '?' alone after a name is still refused", "[parser][lenient]") {
  CHECK_THROWS_AS(parse_domain("(define (domain d) (:predicates (p? )))", "d.pddl"), InputError);
}

TEST_CASE("a type declared twice has the parents of both", "[parser][lenient]") {
  const std::string text =
      "(define (domain storage-like)\n"
      "  (:requirements :typing)\n"
      "  (:types hoist surface area - object\n"
      "          storearea - area\n"
      "          area crate - surface)\n"
      "  (:predicates (on ?x - surface) (in ?s - area))\n"
      "  (:action a :parameters (?s - storearea) :precondition (on ?s) :effect (in ?s)))\n";
  const Domain d = parse_domain(text, "d.pddl");
  std::vector<std::string> notes;
  CHECK(check_domain(d, text, &notes).empty());  // storearea fits a surface through area
  REQUIRE(notes.size() == 1);
  CHECK(notes[0] ==
        "d.pddl:5:11: type 'area' declared again (first at 3:25): it has the parent types of "
        "both, as Fast Downward reads it");
  const TypeTable types(d, nullptr);
  CHECK(types.is_subtype("area", "surface"));
  CHECK(types.is_subtype("storearea", "surface"));
  CHECK_FALSE(types.is_subtype("area", "crate"));
}

TEST_CASE("a type declared twice must still not be its own ancestor", "[parser][lenient]") {
  const std::string text =
      "(define (domain d) (:requirements :typing)\n"
      "  (:types a - object b - a a - b) (:predicates (p ?x - a)))\n";
  CHECK_THROWS_WITH(check_domain(parse_domain(text, "d.pddl"), text),
                    Contains("cyclic type hierarchy"));
}

TEST_CASE("'- type' with no name before it is ignored", "[parser][lenient]") {
  const std::string text =
      "(define (problem p) (:domain d)\n"
      "  (:objects - place a b - place)\n"
      "  (:init) (:goal (and)))\n";
  const Problem p = parse_problem(text, "p.pddl");
  REQUIRE(p.objects.size() == 2);
  CHECK(p.objects[0].name == "a");
  CHECK(p.objects[1].types == std::vector<std::string>{"place"});
  REQUIRE(p.leniencies.size() == 1);
  CHECK(p.leniencies[0] ==
        "p.pddl:2:13: '-' without a name before it in ':objects' is ignored, as Fast Downward "
        "does");
}

TEST_CASE("'(not ...)' in :init is checked, then ignored", "[parser][lenient]") {
  const Domain d = parse_domain(
      "(define (domain d) (:predicates (p ?x) (q ?x)) (:action a :parameters (?x) "
      ":precondition (p ?x) :effect (q ?x)))",
      "d.pddl");
  const std::string text =
      "(define (problem p) (:domain d) (:objects o)\n"
      "  (:init (p o)\n"
      "         (not (q o)))\n"
      "  (:goal (q o)))\n";
  const Problem p = parse_problem(text, "p.pddl");
  REQUIRE(p.init.size() == 1);
  REQUIRE(p.init_false.size() == 1);
  CHECK(p.init_false[0].predicate == "q");
  CHECK(check_problem(d, p, text).empty());
  REQUIRE(p.leniencies.size() == 1);
  CHECK_THAT(p.leniencies[0], Contains("p.pddl:3:10: '(not ...)' in ':init' is ignored"));

  // What FD refuses: an atom both true and false, an undefined predicate under `not`.
  const std::string both =
      "(define (problem p) (:domain d) (:objects o)\n"
      "  (:init (p o) (not (p o))) (:goal (q o)))\n";
  CHECK_THROWS_WITH(check_problem(d, parse_problem(both, "p.pddl"), both),
                    Contains("p.pddl:2:21: error: (p o) is both true and false in ':init'"));
  const std::string undefined =
      "(define (problem p) (:domain d) (:objects o)\n"
      "  (:init (not (r o))) (:goal (q o)))\n";
  CHECK_THROWS_WITH(check_problem(d, parse_problem(undefined, "p.pddl"), undefined),
                    Contains("undefined predicate 'r'"));
  CHECK_THROWS_AS(parse_problem("(define (problem p) (:domain d) (:init (not (p o) (q o))) "
                                "(:goal (q o)))",
                                "p.pddl"),
                  InputError);
}

TEST_CASE("a predicate declared twice the same way is read once", "[parser][lenient]") {
  const std::string text =
      "(define (domain d) (:requirements :typing) (:types t)\n"
      "  (:predicates (p ?x - t) (q) (p ?y - t)))\n";
  const auto notes = domain_leniencies(text);
  CHECK(parse_domain(text, "d.pddl").predicates.size() == 2);
  REQUIRE(notes.size() == 1);
  CHECK(notes[0] ==
        "d.pddl:2:31: predicate 'p' declared twice the same way (first at 2:16), read once as "
        "Fast Downward does");
  // Two different declarations are ambiguous: refused.
  const std::string other =
      "(define (domain d) (:requirements :typing) (:types t u)\n"
      "  (:predicates (p ?x - t) (p ?y - u)))\n";
  CHECK_THROWS_WITH(check_domain(parse_domain(other, "d.pddl"), other),
                    Contains("duplicate predicate 'p' with other parameters"));
}

TEST_CASE("requirement ':negation' is ':negative-preconditions'", "[parser][lenient]") {
  const std::string text =
      "(define (domain d) (:requirements :strips :negation)\n"
      "  (:predicates (p) (q)) (:action a :precondition (not (p)) :effect (q)))\n";
  const Domain d = parse_domain(text, "d.pddl");
  std::vector<std::string> notes;
  CHECK(check_domain(d, text, &notes).empty());  // no "requirement not declared" warning
  REQUIRE(notes.size() == 1);
  CHECK_THAT(notes[0], Contains("d.pddl:1:43: requirement ':negation' is read as "
                                "':negative-preconditions'"));
}

TEST_CASE("the lenient ferry loads with every leniency noted", "[parser][lenient]") {
  const auto dir = test::source_dir() / "tests" / "data" / "lenient";
  const ParsedTask task =
      load_task((dir / "domain.pddl").string(), (dir / "problem.pddl").string());
  CHECK(task.warnings.empty());
  std::vector<std::string> kinds;
  for (const std::string& l : task.leniencies) {
    for (const char* kind : {"directly followed by", "declared again", "declared twice",
                             "':negation'", "'-' without a name", "'(not ...)' in ':init'"})
      if (l.find(kind) != std::string::npos) kinds.push_back(kind);
  }
  CHECK(kinds.size() == 6);
  CHECK(task.leniencies.size() == 6);
}
