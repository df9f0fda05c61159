// The extended state-transition system T' of the paper (section 3.1): the plan's states
// s_0 .. s_n, the states added for the two failure situations, the transitions between
// them, and, from one backward pass, every state's cost to the goal through a recovery.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/int_packer.h"
#include "planner/plan.h"
#include "planner/state_registry.h"
#include "planner/successor_generator.h"
#include "reactive/failures/failure_model.h"
#include "reactive/tprime/atom_index.h"
#include "reactive/tprime/column.h"
#include "reactive/tprime/kernels.h"
#include "reactive/tprime/match_tree.h"
#include "reactive/tprime/string_table.h"
#include "reactive/tprime/task_view.h"
#include "reactive/tprime/team_arrays.h"
#include "sas/pddl_text.h"
#include "sas/task.h"

namespace mars::reactive {

class GroundModel;  // reactive/failures/ground_model.h

// How a state entered T'. NoEffect: found by a search for the first situation (a_{i+1}
// had no effect in s_i); Exogenous: s_i with one precondition variable of a_{i+1} changed;
// Intermediate: found by a search from an exogenous state.
enum class StateKind : std::uint8_t { Plan = 0, NoEffect = 1, Exogenous = 2, Intermediate = 3 };
const char* kind_name(StateKind kind);

enum class StaticEvents { Off, Relations, All };
const char* static_events_name(StaticEvents mode);
StaticEvents parse_static_events(const std::string& name);  // throws UsageError

// Which variables the second situation changes at step i: those of a_{i+1}'s
// preconditions (the paper), or every variable of the kernel K_i (a package that falls out
// of a truck and is needed five steps later).
enum class Events { Preconditions, Kernel };

// seed_search of a state: None (not a seed's root, or its search connected), Exhausted (its
// search, with the agent's operators from the seed's step s_i on, met every state it could
// reach without reaching a kernel: no recovery, proven), Cut (stopped by a budget).
enum class SeedSearch : std::uint8_t { None = 0, Exhausted = 1, Cut = 2 };

enum class Rejoin { Next, Any };  // recover to s_{i+1} only, or to any later plan state
enum class Match { Kernel, Exact };

struct ExtendOptions {
  std::string agent;  // empty: all operators
  // The team `agent` belongs to (plan.json "team" of `mars plan --agents`): its operators
  // are those it owns, and only its own steps are seeded (the other agents' steps are
  // what it sees happen). Empty: the operators with `agent` among their arguments.
  std::vector<std::string> team;
  Rejoin rejoin = Rejoin::Any;
  Match match = Match::Kernel;
  long long seed_budget = 2000;   // expansions per seed search
  long long max_states = 500000;  // states in T' (stops cleanly, keeps what it had)
  // Threads searching seeds ahead of their turn; T' is the same for any number (not stored).
  int threads = 1;
  std::optional<double> time_limit_s;
  std::optional<std::size_t> memory_limit_bytes;  // resident memory; stops like the time limit
  bool first_situation = true;
  bool exogenous = true;
  Events events = Events::Preconditions;
  // Second situation on static atoms too: the static preconditions of the plan's actions
  // become state variables of T' (reactive/tprime/static_events.h) and are seeded false. Relations
  // (static predicates of two or more arguments: roads, traverses, visibility) by default;
  // unary ones are mostly types in untyped domains ("(truck t1)"), seeded only under All or
  // when named in exogenous_predicates.
  StaticEvents static_events = StaticEvents::Relations;
  // Seed only changes of atoms of these predicates (fluent and static); empty: all.
  std::vector<std::string> exogenous_predicates;
  // T' keeps the plan's states, the seeds and the recoveries the searches found. False
  // (--keep-unrecoverable): also every state the searches met, recoverable or not (a repair
  // from those could only say "no path", which the online search says as well).
  bool prune_unrecoverable = true;
  // A failure model (docs/failure-models.md): with it, the second situation's seeds are the
  // states the model's events make from the plan's states (one event, then a second as
  // `failure_pairs` allows, most likely first), the first situation is seeded where an
  // action can have no effect, and the static atoms an event can delete become variables
  // (static_events, events and exogenous_predicates then do not apply). Null: the seeding
  // above, the paper's.
  std::shared_ptr<const FailureModel> failures;
  long long failure_pairs = 500;  // seeds of two events at most
  // The work T' may spend on its seeds, in expansions (-1: no bound): the seed searches'
  // expansions, and with a failure model the event instances applied to find the seeds
  // (kEventsPerExpansion of them count as one). Within it the seeds go most likely first:
  // one event or a first no-effect by probability, then two events as the budget leaves
  // (those of the nearest steps first), then the second round; the rest stay untried.
  long long work_budget = -1;
  // `failures` grounded on this T''s PDDL before (a party keeps it from one T' to the next
  // while its problem stays the same); null: grounded by extend.
  std::shared_ptr<const GroundModel> grounded_failures;
};

// Seeds of one situation at one step: tried = connected + unconnected + cut.
struct SeedCounts {
  int seeds = 0;  // seeds of this situation at this step
  int tried = 0;
  int connected = 0;    // its search reached a plan state
  int unconnected = 0;  // its search exhausted its space: no recovery within T'
  int cut = 0;          // stopped by a budget (per-seed expansions, states, time)
};

struct StepFigures {
  SeedCounts no_effect;  // first situation
  SeedCounts exogenous;  // second situation
};

// What a failure model made of T': the probability per tick of one failure at the plan's
// (own) steps, summed over the steps, and how much of it T' answers by lookup. A failure is
// an event after which the plan no longer works from there (K_i broken), or a no-effect.
struct FailureFigures {
  bool model = false;
  std::string path;         // the model file
  int event_instances = 0;  // ground events of the model on the problem
  double mass = 0;          // of the failures
  double covered = 0;       // of them: a state of T' with a stored recovery (or a retry)
  double harmless = 0;      // events after which the plan still works: not failures
  double outside = 0;       // failures whose state T' cannot hold (outside the task, ...)
  double no_effect_mass = 0;
  double no_effect_around = 0;  // of it: T' also holds a way around the action
  long long single_seeds = 0;
  long long pair_seeds = 0;  // second events seeded, most likely first
  double pair_mass = 0;      // of every pair of events met (second order: apart from mass)
  double pair_seeded = 0;
  double pair_covered = 0;
  // The chance that a failure drawn from the model is answered from T' without search.
  double coverage() const { return mass > 0 ? covered / mass : 1; }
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
  bool memory_limit_hit = false;
  double seconds = 0;
  std::vector<StepFigures> steps;  // per plan step i = 0 .. n-1 (seeds at s_i)
  int static_variables = 0;        // static atoms made variables for the static events
  FailureFigures failures;
  // With a work budget: the work spent (expansions, and event instances applied in
  // expansions), and whether the budget left seeds untried.
  long long work = 0;
  bool work_budget_hit = false;
};

// Event instances applied while seeding from a failure model counted as one expansion of a
// seed search (satellite p06, thread CPU: one expansion costs 2.5 to 3.7 event instances;
// 8 lets the cheap seeding run a little further than its share).
inline constexpr long long kEventsPerExpansion = 8;

struct Transition {
  int from = 0;
  int to = 0;
  int op = 0;
};

inline constexpr long long kNoPath = -1;

// What owns the mapping of a binary T' (reactive/tprime/ts_binary.cpp), which every view of
// that T' points into: kept by the T' and by what it hands out.
class StoredParts {
 public:
  virtual ~StoredParts() = default;
};

struct TransitionSystem {
  // The task T' is built on: plan.json's, plus a variable per static atom when static
  // events are on (the plan's operator indices are unchanged). Queries read its view
  // (reactive/tprime/task_view.h); a mapped binary T' makes the sas::Task only when asked
  // for it (replanning, a .sas, a search over other agents' operators).
  const sas::Task& task() const { return task_source->task(); }
  const TaskView& view() const { return task_source->view(); }
  void set_task(sas::Task task) { task_source = std::make_shared<TaskSource>(std::move(task)); }
  std::shared_ptr<const TaskSource> task_source = std::make_shared<TaskSource>(sas::Task{});
  sas::PddlText pddl;  // the PDDL the task came from, for grounding again (may be empty)
  planner::Plan plan;
  ExtendOptions options;
  ExtendFigures figures;

  std::vector<int> plan_state_ids;     // s_0 .. s_n as state ids
  std::vector<PartialState> kernels;   // K_0 .. K_n
  std::vector<long long> suffix_cost;  // cost of a_{i+1} .. a_n, per step i

  // The states, packed as the planner packs them, in a registry of ids.
  std::unique_ptr<planner::IntPacker> packer;
  std::unique_ptr<planner::StateRegistry> states;

  // Per state (declared once, in for_each_state_field below):
  Column<std::uint8_t> kind;  // StateKind
  Column<int> step;           // the plan step the state belongs to (its seed's s_i)
  Column<int> changed_var;    // exogenous states: the variable changed; else -1
  // The highest step i the state is back on the plan at (satisfies K_i, or equals s_i in
  // exact mode), or -1.
  Column<int> on_plan_step;
  // From the backward pass: cost to the goal (recovery + plan suffix from the step
  // rejoined; kNoPath when no recovery is known), the next action and state on the best
  // recovery, and the step the recovery rejoins the plan at.
  Column<long long> cost_to_go;
  Column<int> next_op;
  Column<int> next_state;
  Column<int> rejoin_step;
  // Seeds of a failure model: the event(s) that make the state, an index into seed_labels
  // ("(block-path dust-storm w2 w1)@0": the event and the step it happened at, a second
  // event after a space), or -1; and the probability per tick of the failures that make
  // it, in units of 10^-12 (reactive/tprime/model_seeds.h).
  Column<int> seed_event;
  Column<long long> seed_ppt;
  std::vector<std::string> seed_labels;
  // How the search of a second-situation seed (a state of kind Exogenous, made at its step)
  // ended when it found no recovery: SeedSearch below. What lets a repair from that state
  // answer from T' that the agent cannot get back alone, without searching again.
  Column<std::uint8_t> seed_search;

  // Transitions in compressed sparse rows: those of state s are edge_to / edge_op at
  // [out_begin[s], out_begin[s + 1]).
  Column<long long> out_begin;
  Column<int> edge_to;
  Column<int> edge_op;

  // Per operator, 1 when it is one of options.agent's in options.team (reactive/agents/
  // agents.h): stored in a binary T'; empty: found from the operators' names when needed.
  Column<std::uint8_t> agent_mask;
  // The task's atoms as the observation reader looks them up (stored in a binary T'; null:
  // built from the task when needed).
  std::shared_ptr<const AtomIndex> atom_index;
  // The plan's actions as PDDL, "(navigate rover-a w2 w1)" per step (stored in a binary T',
  // what answers print of the rest of the plan; empty: made from the operators' names).
  StringTable plan_actions;
  std::string plan_action(int step) const;
  // The task's successor generator and the team of options.team (stored in a binary T';
  // null: made from the task when needed).
  std::shared_ptr<const MatchTree> successor_tree;
  std::shared_ptr<const TeamArrays> team_arrays;
  // The stored recoveries by kernel (reactive/tprime/recovery_index.h; stored in a binary
  // T', null: built when first needed).
  std::shared_ptr<const MatchTree> recovery_tree;
  // The second situation's seeds by step and changed variable (reactive/tprime/near_plan.h;
  // stored in a binary T', empty: made when first needed).
  Column<long long> seed_index;

  // Set for a mapped binary T': what it stores (and the mapping), and the checks its packed
  // states and their hash table run block by block on first use.
  std::shared_ptr<const StoredParts> stored;
  const BlockCheck* state_check = nullptr;
  const BlockCheck* table_check = nullptr;

  int num_states() const { return states ? states->size() : 0; }
  long long num_transitions() const { return static_cast<long long>(edge_to.size()); }
  int plan_length() const { return static_cast<int>(plan.operators.size()); }
  int num_variables() const { return view().num_variables(); }

  StateKind kind_of(int id) const { return static_cast<StateKind>(kind[id]); }
  // f(from, to, op) for every transition, by source state.
  template <typename F>
  void for_each_transition(F&& f) const {
    for (int s = 0; s < num_states(); ++s)
      for (long long k = out_begin[s]; k < out_begin[s + 1]; ++k) f(s, edge_to[k], edge_op[k]);
  }
  std::vector<int> state(int id) const;
  void state(int id, std::vector<int>& values) const;
  int find(std::span<const int> values) const;  // -1 when absent
  int find_packed(const planner::PackedWord* packed) const;
  // Checks every block of a mapped T' now (before its arrays are read whole, by a writer).
  void check_all() const;
  // Bytes per state: the packed state plus the per-state fields.
  std::size_t bytes_per_state() const;
};

// The per-state fields, each with its name (the ts.json key and the binary section) and the
// range its values must lie in: writers, readers and pruning walk this one list, so a new
// field is one line here. f(name, column, lo, hi).
template <typename TS, typename F>
void for_each_state_field(TS& ts, F&& f) {
  const long long n = ts.plan_length();
  const long long vars = ts.view().num_variables();
  const long long ops = ts.view().num_operators();
  const long long count = ts.num_states();
  f("kind", ts.kind, 0, 3);
  f("step", ts.step, 0, n);
  f("changed_var", ts.changed_var, -1, vars - 1);
  f("on_plan_step", ts.on_plan_step, -1, n);
  f("cost_to_go", ts.cost_to_go, -1, 1LL << 60);
  f("next_op", ts.next_op, -1, ops - 1);
  f("next_state", ts.next_state, -1, count - 1);
  f("rejoin_step", ts.rejoin_step, -1, n);
  f("seed_event", ts.seed_event, -1, static_cast<long long>(ts.seed_labels.size()) - 1);
  f("seed_ppt", ts.seed_ppt, 0, 1LL << 50);
  f("seed_search", ts.seed_search, 0, 2);
}

// An empty T' for `task`: the packer and an empty registry.
void init_states(TransitionSystem& ts);
// Builds out_begin / edge_to / edge_op from transitions (kept in their order per state).
void set_transitions(TransitionSystem& ts, const std::vector<Transition>& transitions);

// The highest step `state` is back on the plan at under `match`, or -1.
int on_plan_step(const TransitionSystem& ts, std::span<const int> state);

// Builds T' for `plan` on `task` (the plan must be executable; throws InputError if not).
TransitionSystem extend(const sas::Task& task, const planner::Plan& plan,
                        const ExtendOptions& options, sas::PddlText pddl = {});

// The backward multi-source Dijkstra filling cost_to_go / next_op / next_state /
// rejoin_step from on_plan_step and the transitions.
void compute_costs_to_go(TransitionSystem& ts);

}  // namespace mars::reactive
