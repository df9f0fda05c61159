// The names a PDDL task knows (predicates with their arity, objects and constants), read
// from the PDDL text plan.json carries. It tells an atom the task cannot express (a known
// predicate over known objects that the translator never reached: a real event) from a
// misspelling (bad input).
#pragma once

#include <string>
#include <unordered_map>
#include <unordered_set>

#include "sas/pddl_text.h"

namespace mars::reactive {

class Vocabulary {
 public:
  // Throws InputError when the carried text does not parse (a damaged plan.json).
  explicit Vocabulary(const sas::PddlText& text);
  // Empty when the normalized atom "(pred a b)" uses only known names with the right
  // arity; otherwise why not ("unknown predicate 'pred'", ...).
  std::string why_unknown(const std::string& normalized_atom) const;

 private:
  std::unordered_map<std::string, int> arity_;
  std::unordered_set<std::string> objects_;
};

}  // namespace mars::reactive
