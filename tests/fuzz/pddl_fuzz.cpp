// libFuzzer target for the PDDL front end. The first byte picks what the rest is: a domain
// (parsed and checked; one with durative actions is also translated against a small fixed
// problem), or a problem checked against a fixed classical domain, or against a fixed
// temporal domain and then translated (sas/temporal_translate.h). Anything but a mars::Error
// escaping, a crash, a sanitizer report or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/limits.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "sas/temporal_translate.h"

namespace {

const char* kDomain = R"(
(define (domain fuzz)
  (:requirements :adl :action-costs)
  (:types place locatable - object rover sample - locatable base - place)
  (:constants home - base)
  (:predicates (at ?x - locatable ?p - place) (road ?a ?b - place) (free ?r - rover)
               (marked ?x - (either place sample)))
  (:functions (total-cost) - number (distance ?a ?b - place) - number)
  (:action drive :parameters (?r - rover ?a ?b - place)
    :precondition (and (at ?r ?a) (road ?a ?b) (not (= ?a ?b)))
    :effect (and (not (at ?r ?a)) (at ?r ?b) (increase (total-cost) (distance ?a ?b)))))
)";

// PDDL 2.1: durations from static functions, the three times of conditions, forall and when
// around timed effects, an instantaneous action beside them.
const char* kTemporalDomain = R"(
(define (domain fuzz-time)
  (:requirements :typing :durative-actions :numeric-fluents :conditional-effects)
  (:types rover place)
  (:predicates (at ?r - rover ?p - place) (road ?a ?b - place) (free ?r - rover) (seen ?p - place))
  (:functions (distance ?a ?b - place) (speed ?r - rover))
  (:durative-action drive :parameters (?r - rover ?a ?b - place)
    :duration (= ?duration (/ (distance ?a ?b) (speed ?r)))
    :condition (and (at start (at ?r ?a)) (at start (free ?r)) (over all (road ?a ?b)))
    :effect (and (at start (not (at ?r ?a))) (at start (not (free ?r))) (at end (at ?r ?b))
                 (at end (free ?r))
                 (forall (?p - place) (when (at end (road ?b ?p)) (at end (seen ?p))))))
  (:action rest :parameters (?r - rover) :precondition (free ?r) :effect (and)))
)";

const char* kTemporalProblem = R"(
(define (problem fuzz-time-p) (:domain fuzz-time)
  (:objects r - rover a b c - place)
  (:init (at r a) (free r) (road a b) (road b c) (= (distance a b) 4) (= (distance b c) 2)
         (= (speed r) 2))
  (:goal (and (at r c) (seen c))))
)";

void translate_temporal(const mars::pddl::Domain& domain, const mars::pddl::Problem& problem) {
  if (domain.durative_actions.empty()) return;
  mars::ResourceLimits limits(2.0, std::nullopt);  // a grounding that blows up stops, located
  mars::sas::translate_temporal(domain, problem, {}, limits);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const mars::pddl::Domain domain = mars::pddl::parse_domain(kDomain, "fuzz.pddl");
  static const mars::pddl::Domain temporal =
      mars::pddl::parse_domain(kTemporalDomain, "fuzz-time.pddl");
  static const mars::pddl::Problem temporal_problem =
      mars::pddl::parse_problem(kTemporalProblem, "fuzz-time-p.pddl");
  std::vector<std::string> leniencies;
  try {
    if (data[0] & 1) {
      const bool against_temporal = (data[0] & 2) != 0;
      const auto problem = mars::pddl::parse_problem(text, "input.pddl");
      mars::pddl::check_problem(against_temporal ? temporal : domain, problem, text, &leniencies);
      if (against_temporal) translate_temporal(temporal, problem);
    } else {
      const auto d = mars::pddl::parse_domain(text, "input.pddl");
      mars::pddl::check_domain(d, text, &leniencies);
      if (data[0] & 2) {
        mars::pddl::check_problem(d, temporal_problem, kTemporalProblem, &leniencies);
        translate_temporal(d, temporal_problem);
      }
    }
  } catch (const mars::Error&) {
    // Bad input, located: the expected outcome for most inputs.
  }
  return 0;
}
