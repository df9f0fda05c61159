// The extended state-transition system T' of the paper (section 3.1): the plan's states
// s_0 .. s_n, the states added for the two failure situations, the transitions between
// them, and, from one backward pass, every state's cost to the goal through a recovery.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planner/plan.h"
#include "reactive/kernels.h"
#include "reactive/state_store.h"
#include "sas/load.h"
#include "sas/task.h"

namespace mars::reactive {

// How a state entered T'. NoEffect: found by a search for the first situation (a_{i+1}
// had no effect in s_i); Exogenous: s_i with one precondition variable of a_{i+1} changed;
// Intermediate: found by a search from an exogenous state.
enum class StateKind : std::uint8_t { Plan = 0, NoEffect = 1, Exogenous = 2, Intermediate = 3 };
const char* kind_name(StateKind kind);

enum class StaticEvents { Off, Relations, All };
const char* static_events_name(StaticEvents mode);
StaticEvents parse_static_events(const std::string& name);  // throws UsageError

enum class Rejoin { Next, Any };  // recover to s_{i+1} only, or to any later plan state
enum class Match { Kernel, Exact };

struct ExtendOptions {
  std::string agent;             // empty: all operators
  Rejoin rejoin = Rejoin::Any;
  Match match = Match::Kernel;
  long long seed_budget = 2000;  // expansions per seed search
  long long max_states = 500000; // states in T' (stops cleanly, keeps what it had)
  std::optional<double> time_limit_s;
  bool first_situation = true;
  bool exogenous = true;
  // Second situation on static atoms too: the static preconditions of the plan's actions
  // become state variables of T' (reactive/static_events.h) and are seeded false. Relations
  // (static predicates of two or more arguments: roads, traverses, visibility) by default;
  // unary ones are mostly types in untyped domains ("(truck t1)"), seeded only under All or
  // when named in exogenous_predicates.
  StaticEvents static_events = StaticEvents::Relations;
  // Seed only changes of atoms of these predicates (fluent and static); empty: all.
  std::vector<std::string> exogenous_predicates;
  // Drop the states found by the searches that have no recovery: a repair could only say
  // "no path" from them, which the online search says as well; they are most of T''s size.
  // Plan and exogenous states are always kept.
  bool prune_unrecoverable = true;
};

// Seeds of one situation at one step: tried = connected + unconnected + cut.
struct SeedCounts {
  int seeds = 0;        // seeds of this situation at this step
  int tried = 0;
  int connected = 0;    // its search reached a plan state
  int unconnected = 0;  // its search exhausted its space: no recovery within T'
  int cut = 0;          // stopped by a budget (per-seed expansions, states, time)
};

struct StepFigures {
  SeedCounts no_effect;  // first situation
  SeedCounts exogenous;  // second situation
};

struct ExtendFigures {
  long long seeds_no_effect = 0;
  long long seeds_exogenous = 0;
  long long seeds_connected = 0;    // seed search reached a plan state
  long long seeds_unconnected = 0;  // exhausted its space: no recovery within T'
  long long seeds_budget_hit = 0;   // cut: stopped by a budget (expansions, states, time)
  long long seeds_untried = 0;      // never searched: the state or time budget ran out first
  long long expansions = 0;
  long long states_pruned = 0;
  long long transitions_pruned = 0;
  bool state_budget_hit = false;
  bool time_limit_hit = false;
  double seconds = 0;
  std::vector<StepFigures> steps;  // per plan step i = 0 .. n-1 (seeds at s_i)
  int static_variables = 0;        // static atoms made variables for the static events
};

struct Transition {
  int from = 0;
  int to = 0;
  int op = 0;
};

inline constexpr long long kNoPath = -1;

struct TransitionSystem {
  // The task T' is built on: plan.json's, plus a variable per static atom when static
  // events are on (the plan's operator indices are unchanged).
  sas::Task task;
  sas::PddlText pddl;  // the PDDL the task came from, for grounding again (may be empty)
  planner::Plan plan;
  ExtendOptions options;
  ExtendFigures figures;

  std::vector<int> plan_state_ids;  // s_0 .. s_n as state ids
  std::vector<PartialState> kernels;  // K_0 .. K_n
  std::vector<long long> suffix_cost;  // cost of a_{i+1} .. a_n, per step i

  StateStore states;
  std::vector<StateKind> kind;
  std::vector<int> step;         // the plan step the state belongs to (its seed's s_i)
  std::vector<int> changed_var;  // exogenous states: the variable changed; else -1
  std::vector<Transition> transitions;

  // Per state: the highest step i it is back on the plan at (satisfies K_i, or equals
  // s_i in exact mode), or -1.
  std::vector<int> on_plan_step;
  // From the backward pass: cost to the goal (recovery + plan suffix from the step
  // rejoined; kNoPath when no recovery is known), the next action and state on the best
  // recovery, and the step the recovery rejoins the plan at.
  std::vector<long long> cost_to_go;
  std::vector<int> next_op;
  std::vector<int> next_state;
  std::vector<int> rejoin_step;

  int num_states() const { return states.size(); }
  int plan_length() const { return static_cast<int>(plan.operators.size()); }
};

// The highest step `state` is back on the plan at under `match`, or -1.
int on_plan_step(const TransitionSystem& ts, std::span<const int> state);

// Builds T' for `plan` on `task` (the plan must be executable; throws InputError if not).
TransitionSystem extend(const sas::Task& task, const planner::Plan& plan,
                        const ExtendOptions& options, sas::PddlText pddl = {});

// The backward multi-source Dijkstra filling cost_to_go / next_op / next_state /
// rejoin_step from on_plan_step and the transitions.
void compute_costs_to_go(TransitionSystem& ts);

}  // namespace mars::reactive
