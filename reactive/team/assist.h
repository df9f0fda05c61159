// Execution-execution coordination (the paper's section 2 and 3.2): an agent that cannot
// repair a failure alone asks the other agents of its team for fluents <v, d> it needs.
// Each helper looks from its own current state for a path to a state holding them, with
// its own operators, and for its way back onto the team's plan afterwards (a repair on its
// own T'); a cooperation policy says whether it will. The cheapest helper by total cost
// answers; with none, the team replans (the planning agent's: execution/replanning.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/repair/repair.h"
#include "reactive/transport/protocol_words.h"

namespace mars::reactive {

enum class Policy { Always, KeepGoals, Never };
Policy parse_policy(const std::string& name);  // always, keep-goals, never; UsageError
const char* policy_name(Policy policy);

struct AssistRequest {
  std::string from;                  // the agent asking
  std::vector<std::string> fluents;  // atoms "(pred a b)" it needs true
  std::string source = "--fluent";   // where it came from, for messages (a file, or --fluent)
  // The asker's repair proved that no other agent can help (status no-helper): nobody is
  // asked, the team replans.
  bool nobody_can_help = false;
  // Per plan step, whether it is done (the team's progress, when the steps done are not the
  // plan's first ones); empty: the helper's way back infers them from the state.
  std::vector<char> done = {};
};

// One helper: its T' (built on its team plan file) and what it observes now.
struct HelperInput {
  const RepairContext* context = nullptr;
  Observation observation;
  std::string file;  // its T', for messages
};

struct HelperAnswer {
  std::string agent;
  HelpVerdict verdict = HelpVerdict::Cannot;
  std::vector<int> path;  // the helper's operators, to a state holding the fluents
  long long path_cost = 0;
  std::optional<RepairAnswer> back;  // its way back onto the plan after the path
  long long total_cost = -1;         // path + way back + the plan from where it rejoins
  long long expanded = 0;
  double seconds = 0;      // this helper's search and way back, in process (wall clock)
  double cpu_seconds = 0;  // the same in CPU time of the thread
  std::string reason;
};

enum class AssistStatus { Helped, NeedsReplan, Replanned };
const char* assist_status_name(AssistStatus status);

struct AssistAnswer {
  AssistStatus status = AssistStatus::NeedsReplan;
  std::vector<HelperAnswer> helpers;
  int chosen = -1;  // index into helpers
  // The team's continuation from the observed state: the chosen helper's path, its way
  // back, then the plan from the step it rejoins at (PDDL actions).
  std::vector<std::string> continuation;
  // True when the continuation reaches the goal: the helper gets back onto the plan. False
  // when it only keeps its own goals: the asker then repairs again from where the help
  // leaves it (as `mars simulate` does).
  bool complete = false;
  // Replanned (execution/replanning.h): the team's new plan.
  std::vector<std::string> replan_actions;
  std::string reason;
};

struct AssistOptions {
  Policy policy = Policy::KeepGoals;
  long long online_budget = 20000;  // expansions of each helper's search for the fluents
  std::optional<double> time_limit_s;
};

// One helper's answer, as `assist` asks each (and as an agent answers a help request from
// another process): from its T' and its observation. A request it cannot take (a fluent
// that is no value of its task, or one the asker does not share) is a Cannot, with why.
HelperAnswer answer_request(const AssistRequest& request, const HelperInput& helper,
                            const AssistOptions& options, ResourceLimits& limits);

// What the asker weighs of each answer (its own or one read from a message).
struct HelpOffer {
  bool can_help = false;
  bool rejoins = false;  // the helper gets back onto the plan after its path
  long long total_cost = -1;
};
HelpOffer offer_of(const HelperAnswer& answer);
// The helper that answers: the cheapest by total cost among those that get back onto the
// plan first, then among the others that can; -1 when none can.
int choose_helper(const std::vector<HelpOffer>& offers);

// Throws InputError for a request the helpers' task cannot take (a fluent that is no value
// of a variable, one the team does not share, T's of different tasks) and UsageError for
// agents outside the team.
AssistAnswer assist(const AssistRequest& request, const std::vector<HelperInput>& helpers,
                    const AssistOptions& options, ResourceLimits& limits);

}  // namespace mars::reactive
