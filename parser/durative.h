// The grammar of PDDL 2.1's `:durative-action` (level 3): the duration `(= ?duration E)`,
// conditions `at start` / `over all` / `at end`, effects `at start` / `at end` with `forall`
// and `when` around them. What mars does not model is refused where it stands (exit 34):
// duration inequalities, continuous effects (#t), numeric effects, a `when` whose condition
// and effect are at different times. Internal to parser/.
#pragma once

#include "parser/ast.h"
#include "parser/reader.h"

namespace mars::pddl {

// After "(:durative-action": the action, up to and with its closing ')'.
DurativeAction durative_action_section(Reader& in, const Token& keyword);

}  // namespace mars::pddl
