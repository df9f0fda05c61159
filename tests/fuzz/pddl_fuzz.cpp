// libFuzzer target for the PDDL front end. The first byte picks what the rest is: a domain
// (parsed and checked), or a problem checked against a fixed domain. Anything but a
// mars::Error escaping, a crash, a sanitizer report or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const mars::pddl::Domain domain = mars::pddl::parse_domain(kDomain, "fuzz.pddl");
  std::vector<std::string> leniencies;
  try {
    if (data[0] & 1) {
      const auto problem = mars::pddl::parse_problem(text, "input.pddl");
      mars::pddl::check_problem(domain, problem, text, &leniencies);
    } else {
      const auto d = mars::pddl::parse_domain(text, "input.pddl");
      mars::pddl::check_domain(d, text, &leniencies);
    }
  } catch (const mars::Error&) {
    // Bad input, located: the expected outcome for most inputs.
  }
  return 0;
}
