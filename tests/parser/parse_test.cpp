// What the parser puts into the AST: names lower-cased, locations, the shapes of
// conditions and effects, and the warnings of lenient checks.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"

using namespace mars;
using namespace mars::pddl;

TEST_CASE("names are lower-cased, comments skipped, locations kept", "[parser]") {
  const Domain d = parse_domain(
      "; comment\n"
      "(DEFINE (Domain BlocksWorld) ; trailing comment\n"
      "  (:REQUIREMENTS :STRIPS)\n"
      "  (:Predicates (On ?X ?Y) (Clear ?x))\n"
      "  (:action Stack :Parameters (?A ?b)\n"
      "    :precondition (AND (clear ?A) (Clear ?B))\n"
      "    :effect (and (ON ?a ?b) (not (clear ?b)))))\n",
      "bw.pddl");
  CHECK(d.file == "bw.pddl");
  CHECK(d.name == "blocksworld");
  CHECK(d.location.line == 2);
  CHECK(d.location.column == 1);
  REQUIRE(d.requirements.size() == 1);
  CHECK(d.requirements[0].name == ":strips");
  CHECK(d.requirements[0].location.line == 3);
  CHECK(d.requirements[0].location.column == 18);
  REQUIRE(d.predicates.size() == 2);
  CHECK(d.predicates[0].name == "on");
  CHECK(d.predicates[0].parameters[0].name == "?x");
  CHECK(d.predicates[0].parameters[0].types == std::vector<std::string>{"object"});
  CHECK(d.predicates[1].location.line == 4);
  CHECK(d.predicates[1].location.column == 27);
  REQUIRE(d.actions.size() == 1);
  const Action& a = d.actions[0];
  CHECK(a.name == "stack");
  CHECK(a.location.line == 5);
  REQUIRE(a.precondition);
  CHECK(a.precondition->kind == Condition::Kind::And);
  REQUIRE(a.precondition->children.size() == 2);
  const Condition& c = a.precondition->children[1];
  CHECK(c.kind == Condition::Kind::Atom);
  CHECK(c.atom.predicate == "clear");
  CHECK(c.atom.args[0].name == "?b");
  CHECK(c.atom.args[0].kind == Term::Kind::Variable);
  CHECK(c.atom.location.line == 6);
  CHECK(c.atom.location.column == 35);
  CHECK(c.atom.args[0].location.column == 42);
  REQUIRE(a.effect);
  REQUIRE(a.effect->children.size() == 2);
  CHECK(a.effect->children[0].kind == Effect::Kind::Add);
  CHECK(a.effect->children[1].kind == Effect::Kind::Delete);
  CHECK(a.effect->children[1].atom.predicate == "clear");
  CHECK(check_domain(d).empty());
}

TEST_CASE("typed lists, either, constants, functions", "[parser]") {
  const Domain d = parse_domain(R"(
    (define (domain t) (:requirements :typing :action-costs)
      (:types a b - object c - (either a b) d)
      (:constants k1 k2 - a k3)
      (:predicates (p ?x ?y - a ?z - (either a b)))
      (:functions (total-cost) - number (cost ?x - a) - number (untyped ?x)))
  )",
                                "t.pddl");
  REQUIRE(d.types.size() == 4);
  CHECK(d.types[2].name == "c");
  CHECK(d.types[2].types == std::vector<std::string>{"a", "b"});
  CHECK(d.types[3].types == std::vector<std::string>{"object"});
  REQUIRE(d.constants.size() == 3);
  CHECK(d.constants[1].types == std::vector<std::string>{"a"});
  CHECK(d.constants[2].types == std::vector<std::string>{"object"});
  REQUIRE(d.predicates[0].parameters.size() == 3);
  CHECK(d.predicates[0].parameters[0].types == std::vector<std::string>{"a"});
  CHECK(d.predicates[0].parameters[2].types == std::vector<std::string>{"a", "b"});
  REQUIRE(d.functions.size() == 3);
  CHECK(d.functions[1].name == "cost");
  CHECK(d.functions[1].parameters.size() == 1);
}

TEST_CASE("conditions and effects of ADL", "[parser]") {
  const Domain d = parse_domain(R"(
    (define (domain t) (:requirements :adl :action-costs)
      (:predicates (p ?x) (q ?x))
      (:functions (total-cost) (w ?x))
      (:action a :parameters (?x)
        :precondition (and (or (p ?x) (not (q ?x))) (imply (p ?x) (q ?x))
                           (exists (?y) (p ?y)) (forall (?y) (q ?y)) (not (= ?x ?x)) ())
        :effect (and (forall (?y) (when (p ?y) (not (q ?y)))) (increase (total-cost) (w ?x))
                     (increase (total-cost) 2.5) ()))
      (:action b :parameters ()))
  )",
                                "t.pddl");
  const Condition& pre = *d.actions[0].precondition;
  REQUIRE(pre.children.size() == 6);
  CHECK(pre.children[0].kind == Condition::Kind::Or);
  CHECK(pre.children[0].children[1].kind == Condition::Kind::Not);
  CHECK(pre.children[1].kind == Condition::Kind::Imply);
  CHECK(pre.children[2].kind == Condition::Kind::Exists);
  CHECK(pre.children[2].variables[0].name == "?y");
  CHECK(pre.children[3].kind == Condition::Kind::Forall);
  CHECK(pre.children[4].children[0].kind == Condition::Kind::Equals);
  CHECK(pre.children[4].children[0].atom.predicate == "=");
  CHECK(pre.children[5].kind == Condition::Kind::And);  // () is true
  CHECK(pre.children[5].children.empty());
  const Effect& eff = *d.actions[0].effect;
  REQUIRE(eff.children.size() == 4);
  const Effect& fa = eff.children[0];
  CHECK(fa.kind == Effect::Kind::Forall);
  REQUIRE(fa.children.size() == 1);
  CHECK(fa.children[0].kind == Effect::Kind::When);
  CHECK(fa.children[0].condition[0].atom.predicate == "p");
  CHECK(fa.children[0].children[0].kind == Effect::Kind::Delete);
  CHECK(eff.children[1].kind == Effect::Kind::Increase);
  CHECK(eff.children[1].target.predicate == "total-cost");
  CHECK(eff.children[1].amount.kind == NumericExpr::Kind::Function);
  CHECK(eff.children[1].amount.function.predicate == "w");
  CHECK(eff.children[2].amount.kind == NumericExpr::Kind::Number);
  CHECK(eff.children[2].amount.number == 2.5);
  CHECK_FALSE(d.actions[1].precondition.has_value());
  CHECK_FALSE(d.actions[1].effect.has_value());
  CHECK(check_domain(d).empty());
}

TEST_CASE("problem: objects, init facts and values, goal, metric", "[parser]") {
  const Problem p = parse_problem(R"(
    (define (problem P1) (:domain T)
      (:objects A B - Thing c)
      (:init (On A B) (= (total-cost) 0) (= (W a) 3))
      (:goal (and (on b a)))
      (:metric minimize (total-cost)))
  )",
                                  "p.pddl");
  CHECK(p.name == "p1");
  CHECK(p.domain_name == "t");
  CHECK(p.domain_name_location.line == 2);
  CHECK(p.domain_name_location.column == 35);
  REQUIRE(p.objects.size() == 3);
  CHECK(p.objects[0].name == "a");
  CHECK(p.objects[0].types == std::vector<std::string>{"thing"});
  CHECK(p.objects[2].types == std::vector<std::string>{"object"});
  REQUIRE(p.init.size() == 1);
  CHECK(p.init[0].predicate == "on");
  REQUIRE(p.init_values.size() == 2);
  CHECK(p.init_values[1].function.predicate == "w");
  CHECK(p.init_values[1].value == 3);
  REQUIRE(p.goal);
  REQUIRE(p.metric);
  CHECK(p.metric->minimize);
  CHECK(p.metric->expression.function.predicate == "total-cost");
}

TEST_CASE("lenient checks warn instead of failing", "[parser][checks]") {
  const Domain d = parse_domain(R"(
    (define (domain w) (:requirements :strips)
      (:types a)
      (:predicates (p ?x - a) (q ?x ?x))
      (:action act :parameters (?x - a)
        :precondition (and (not (p ?x)) (or (p ?x) (p ?x)))
        :effect (when (p ?x) (not (p ?x)))))
  )",
                                "w.pddl");
  const auto warnings = check_domain(d);
  auto has = [&](const std::string& part) {
    for (const auto& w : warnings)
      if (w.find(part) != std::string::npos) return true;
    return false;
  };
  CHECK(has("':typing' not declared"));
  CHECK(has("':negative-preconditions' not declared"));
  CHECK(has("':disjunctive-preconditions' not declared"));
  CHECK(has("':conditional-effects' not declared"));
  CHECK(has("duplicate parameter '?x' in predicate 'q'"));
  CHECK(has("w.pddl:3:"));  // located
  const Problem p = parse_problem(
      "(define (problem x) (:domain other) (:objects o - a) (:init (p o)) (:goal (p o)))",
      "x.pddl");
  const auto pw = check_problem(d, p);
  REQUIRE(pw.size() == 1);
  CHECK(pw[0] == "x.pddl:1:30: problem 'x' names domain 'other', but the domain file defines 'w'");
}

TEST_CASE("either-typed arguments: any overlap is accepted", "[parser][checks]") {
  const Domain d = parse_domain(R"(
    (define (domain e) (:requirements :typing)
      (:types a b c)
      (:constants ka - a kc - c)
      (:predicates (p ?x - (either a b)) (r ?x - a))
      (:action act :parameters (?x - (either a c) ?y - b)
        :precondition (and (p ?x) (p ?y) (p ka) (r ?x))
        :effect (p ?y)))
  )",
                                "e.pddl");
  CHECK(check_domain(d).empty());
  const Domain bad = parse_domain(R"(
    (define (domain e) (:requirements :typing)
      (:types a b c)
      (:constants kc - c)
      (:predicates (p ?x - (either a b)))
      (:action act :parameters () :precondition (p kc)))
  )",
                                  "e.pddl");
  try {
    check_domain(bad);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.message(), Catch::Contains("expected '(either a b)'"));
    CHECK(e.where().line == 6);
  }
}

TEST_CASE("the domain name in a problem may differ, with a warning from load", "[parser]") {
  const Problem p = parse_problem("(define (problem x) (:domain d) (:goal (and)))", "x.pddl");
  CHECK(p.init.empty());
  CHECK(p.objects.empty());
}
