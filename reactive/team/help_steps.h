// Asking the team for help as the asker's reactive planner does it (the paper's section
// 3.2), in steps that only compute: where the help starts, who is asked for which fluents
// (relaxed reachability over each agent's operators proves "nobody can help" before anyone
// searches), how the answers combine, and where the helpers' paths go into the team's plan.
// The reactive planner (execution/reactive_planner.h) sends the requests and waits.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reactive/agents/team.h"
#include "reactive/transport/protocol.h"
#include "sas/task.h"

namespace mars::reactive {

// A step of the plan still to run: its index in the plan and its operator.
struct PlanStep {
  int step = 0;
  int op = 0;
};

// Whether an operator may run in a state: applicable, and not `disabled` (a static fact it
// relies on was observed false, or it keeps doing nothing).
bool runs_in(const sas::Task& task, const std::vector<char>& disabled,
             const std::vector<int>& state, int op);

// Where help for what the asker's remaining steps were to give starts: once the steps
// still to run have run from `now`, those that cannot run dropped (the help takes their
// part), so that the helper keeps its own plan first.
struct HelpStart {
  std::vector<int> state;
  std::vector<std::string> before_help;  // the steps that run first, as actions
  std::vector<SkippedStep> dropped;
};
HelpStart help_after_rest(const sas::Task& task, const std::vector<char>& disabled,
                          const std::vector<int>& now, const std::vector<PlanStep>& rest);

// Who is asked for which fluents.
struct HelpRequests {
  struct Request {
    std::string helper;
    std::vector<std::string> fluents;  // atoms
    // Of a split: the other agents whose own operators reach every one of these fluents too
    // (relaxed), in the team's order, to ask when the helper cannot.
    std::vector<std::string> alternatives;
  };
  std::vector<Request> requests;  // in the team's order
  // Every request asks for all the fluents (the cheapest answer serves); else each asks for
  // its part and every part must be given.
  bool whole = false;
  std::string nobody;  // why nobody can help (no request then)
};
// `present[a]`: whether team.agents[a] is there to be asked. One helper for all the fluents
// when some agent's own operators reach them all from `start` (relaxed; every such agent is
// asked), else each fluent to the first agent in the team's order that reaches it.
HelpRequests choose_requests(const sas::Task& task, const Team& team, const std::string& asker,
                             const std::vector<char>& present, const std::vector<int>& start,
                             const std::vector<sas::Fact>& needed);

// The helpers' paths out of their answers (one per request, in order): the cheapest
// helper's when one helper can do all (assist.h's choose_helper), else every part in the
// order asked; nullopt with `why_not` when that help is not there.
struct HelpPaths {
  std::vector<std::string> actions;
  std::vector<std::string> helpers;
  // The same with each helper's way back onto its own part of the plan after its path,
  // where it gave one: the help as the helper would run it.
  std::vector<std::string> with_back;
};
std::optional<HelpPaths> combine_answers(const HelpRequests& asked,
                                         const std::vector<HelpAnswerBody>& answers,
                                         std::string& why_not);

// The team's plan after help for a fluent a step needs now: the steps still to run with
// the helpers' paths (`paths`, operators) put in at the earliest place from which the plan
// reaches the goal from `now` (the steps the help made needless, which can no longer run,
// drop out). nullopt when no place does: then the asker finds its own way back from where
// the paths leave the world.
struct SplicedPlan {
  std::vector<std::string> actions;
  std::vector<SkippedStep> skipped;
};
std::optional<SplicedPlan> splice_paths(const sas::Task& task, const std::vector<char>& disabled,
                                        const std::vector<int>& now,
                                        const std::vector<PlanStep>& rest,
                                        const std::vector<int>& paths);

}  // namespace mars::reactive
