#include "parser/types.h"

#include <catch2/catch.hpp>

#include "parser/parser.h"

using namespace mars::pddl;
using Names = std::vector<std::string>;

namespace {

const char* kDomain = R"(
  (define (domain t) (:requirements :typing)
    (:types vehicle place - object
            truck plane - vehicle
            city airport - place
            cargo-plane - plane)
    (:constants hq - city)
    (:predicates (at ?v - vehicle ?p - place)))
)";
const char* kProblem = R"(
  (define (problem p) (:domain t)
    (:objects t1 t2 - truck p1 - cargo-plane a1 - airport c1 - city
              amph - (either truck plane) thing)
    (:init) (:goal (and)))
)";

}  // namespace

TEST_CASE("TypeTable: hierarchy", "[parser][types]") {
  const Domain d = parse_domain(kDomain, "d.pddl");
  const TypeTable types(d, nullptr);
  CHECK(types.has_type("object"));
  CHECK(types.has_type("cargo-plane"));
  CHECK_FALSE(types.has_type("boat"));
  CHECK(types.is_subtype("cargo-plane", "vehicle"));
  CHECK(types.is_subtype("cargo-plane", "cargo-plane"));
  CHECK(types.is_subtype("truck", "object"));
  CHECK(types.is_subtype("boat", "object"));  // all <= object, even unknown names
  CHECK_FALSE(types.is_subtype("vehicle", "truck"));
  CHECK_FALSE(types.is_subtype("truck", "plane"));
  CHECK_FALSE(types.is_subtype("city", "vehicle"));
  // Without a problem only the constants are objects.
  CHECK(types.all_objects() == Names{"hq"});
  CHECK(types.objects_of("place") == Names{"hq"});
  CHECK(types.objects_of("vehicle").empty());
  CHECK(types.objects_of("no-such-type").empty());
}

TEST_CASE("TypeTable: objects by type, either-types, order", "[parser][types]") {
  const Domain d = parse_domain(kDomain, "d.pddl");
  const Problem p = parse_problem(kProblem, "p.pddl");
  const TypeTable types(d, &p);
  CHECK(types.all_objects() == Names{"hq", "t1", "t2", "p1", "a1", "c1", "amph", "thing"});
  CHECK(types.objects_of("object") == types.all_objects());
  CHECK(types.objects_of("truck") == Names{"t1", "t2", "amph"});
  CHECK(types.objects_of("plane") == Names{"p1", "amph"});
  // amph is a truck and a plane, hence a vehicle once, not twice.
  CHECK(types.objects_of("vehicle") == Names{"t1", "t2", "p1", "amph"});
  CHECK(types.objects_of("place") == Names{"hq", "a1", "c1"});
  CHECK(types.objects_of("city") == Names{"hq", "c1"});
  CHECK(types.objects_of_any({"city", "airport"}) == Names{"hq", "a1", "c1"});
  CHECK(types.objects_of_any({"truck", "plane"}) == Names{"t1", "t2", "p1", "amph"});
  CHECK(types.object_has_type("amph", "truck"));
  CHECK(types.object_has_type("amph", "plane"));
  CHECK(types.object_has_type("amph", "object"));
  CHECK_FALSE(types.object_has_type("amph", "cargo-plane"));
  CHECK(types.object_has_type("p1", "vehicle"));
  CHECK_FALSE(types.object_has_type("t1", "place"));
  CHECK(types.object_has_type("thing", "object"));
  CHECK_FALSE(types.object_has_type("thing", "vehicle"));
  CHECK_FALSE(types.object_has_type("nobody", "object"));
}

TEST_CASE("TypeTable: a parent named only as a parent is a type", "[parser][types]") {
  const Domain d = parse_domain(
      "(define (domain t) (:types truck - vehicle) (:predicates (p ?x - vehicle)))", "d.pddl");
  const TypeTable types(d, nullptr);
  CHECK(types.has_type("vehicle"));
  CHECK(types.is_subtype("truck", "vehicle"));
  CHECK(types.is_subtype("vehicle", "object"));
}

TEST_CASE("TypeTable: an object declared twice is listed once", "[parser][types]") {
  const Domain d = parse_domain(
      "(define (domain t) (:types a b) (:constants k - a) (:predicates (p)))", "d.pddl");
  const Problem p = parse_problem(
      "(define (problem q) (:domain t) (:objects x - a k - b x - b) (:init) (:goal (and)))",
      "p.pddl");
  const TypeTable types(d, &p);
  CHECK(types.all_objects() == Names{"k", "x"});
  CHECK(types.objects_of("a") == Names{"k", "x"});
  CHECK(types.objects_of("b") == Names{"k", "x"});
  CHECK(types.objects_of("object") == Names{"k", "x"});
}
