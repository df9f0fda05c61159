#include "reactive/execution/pddl_check.h"

#include <fmt/format.h>

#include "core/error.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "reactive/observation/reground.h"
#include "validate/execution.h"

namespace mars::reactive {

bool plan_reaches_goal(const sas::PddlText& pddl, const std::vector<std::string>& world,
                       const std::vector<std::string>& actions, std::string& why_not) {
  try {
    const pddl::ParsedTask parsed = pddl::load_task_text(
        pddl.domain, pddl.domain_file, problem_from_state(pddl, world), "the observed world");
    validate::Execution run(parsed.domain, parsed.problem);
    for (std::size_t i = 0; i < actions.size(); ++i) {
      std::size_t pos = 0;
      const pddl::AtomText atom = pddl::read_atom(actions[i], pos, "action");
      if (const auto issue = run.apply({atom.name, atom.args, 0, 0}, static_cast<int>(i) + 1)) {
        why_not = fmt::format("step {} ({}) cannot run: {}", i + 1, actions[i], issue->message);
        return false;
      }
    }
    if (const auto issue = run.goal_issue("the goal does not hold")) {
      why_not = issue->message;
      return false;
    }
    return true;
  } catch (const Error& e) {
    why_not = e.what();
    return false;
  } catch (const pddl::AtomSyntaxError& e) {
    why_not = e.what();
    return false;
  }
}

}  // namespace mars::reactive
