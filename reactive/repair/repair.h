// Repair queries on T' (the paper's section 3.2, and past it): locate the observed state,
// then take the cheapest answer T' holds under the caller's constraints (continuing the
// plan, a stored recovery, or a path over T''s transitions), or search online to the nearest
// kernel — and say which of these answered and why the others did not. Replanning when
// none does is the planning agent's (reactive/execution/replanning.h).
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "planner/search.h"
#include "planner/successor_generator.h"
#include "reactive/agents/team.h"
#include "reactive/observation/observation.h"
#include "reactive/repair/help.h"
#include "reactive/tprime/near_plan.h"
#include "reactive/tprime/rejoins.h"
#include "reactive/tprime/seed_events.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

class KernelDistance;

// NoHelper: the agent cannot recover alone and no other agent's actions reach what it
// needs (proved relaxed): only replanning is left, with the team or without. Unsolvable:
// replanning proved that no plan reaches the goal from the state, and nobody is left to ask
// (a T' of no single agent: every actor's operators are its own); only the planning agent
// says it (execution/replanning.h).
enum class RepairStatus {
  OnPlan,
  Repaired,
  RepairedOnline,
  Replanned,
  NeedsHelp,
  NeedsReplan,
  NoHelper,
  Unsolvable
};
const char* status_name(RepairStatus status);

struct RepairQuery {
  Observation observation;             // the observed state, read by ObservationReader
  std::optional<int> failed_step;      // a_N had no effect: no a_N in the recovery, rejoin >= N
  std::optional<int> at_step;          // the plan had executed this many steps (s_i expected)
  Rejoin rejoin = Rejoin::Any;         // Next: back exactly at the kernel after the failure
  long long online_budget = 20000;     // expansions of the online search
  std::optional<double> time_limit_s;  // for the online search (and a replan after it)
  // Under --agent with no recovery: search with every agent's actions for the fluents the
  // others would have to change (answer.help). Off where nobody would ask (a helper's way
  // back in `assist`).
  bool find_help = true;
  // The plan's first steps are done: the recovery rejoins at this step or later.
  int min_rejoin = 0;
  // Per plan step, whether it is done (a team ahead of the plan's order: the steps done need
  // not be the first ones). Empty: the first min_rejoin steps are. The recovery rejoins at
  // a kernel of the steps still to run (reactive/tprime/rejoins.h).
  std::vector<char> done;
  // Without `done`, a state off the plan's order and outside T' is measured against the
  // steps it shows done (a caller who was not told which steps ran); off for a caller that
  // knows them (the execution loop).
  bool infer_done = true;
  // Operators the recovery must not use (actions that did nothing time and again).
  std::vector<int> excluded_ops;
};

struct RepairAnswer {
  RepairStatus status = RepairStatus::NeedsHelp;
  int state_id = -1;  // the state in T', or -1
  // Not in T': the T' state whose stored recovery, run from the observed state, is the
  // answer (it differs from it only where that recovery does not look), or -1.
  int adapted_from = -1;
  int on_plan_step = -1;      // the highest allowed step whose kernel (or state) the state has
  std::vector<int> recovery;  // operators of ts.task()
  // Replanned (by the planning agent, execution/replanning.h): a plan from a new grounding.
  std::vector<std::string> replan_actions;
  long long recovery_cost = 0;
  long long continue_cost = -1;  // cost of simply continuing the plan, when that is allowed
  // Back on the plan: the plan goes on with step index resume_step (0-based; the plan's
  // length when nothing is left), and runs rest_steps (plan step indices, in order), which
  // cost rest_cost. With the first steps done, rest_steps are resume_step .. n-1.
  int resume_step = -1;
  std::vector<int> rest_steps;
  long long rest_cost = 0;
  // The steps not done that the recovery made needless (it rejoins after them).
  std::vector<int> skipped_steps;
  // Not told which steps are done (RepairQuery::done), and off the plan's order: the steps
  // the state shows done, which the answer's kernels were taken after; else empty.
  std::vector<int> done_inferred;
  long long expanded = 0;  // states expanded by the graph or online search
  bool budget_hit = false;
  std::vector<std::string> disabled_actions;  // operators the observation rules out
  std::vector<HelpNeeded> help;  // needs-help under --agent: what others would have to do
  std::string reason;            // why no cheaper or nearer answer
  std::optional<planner::SearchResult> replan_search;  // planner statistics when it replanned
  // The failure model's event(s) that make the observed state from the expected plan state
  // (a T' built with --failures), for a monitor to log.
  std::optional<EventExplanation> event;
  // Not in T': the plan state it is one or two variables from, and why T' holds no seed
  // equal to it (reactive/tprime/near_plan.h).
  std::optional<NearPlan> near;
};

// What a repair needs besides T' itself. What a binary T' stores (the agent's operators, the
// observation reader's tables, the successor generator) is read from it, not rebuilt; what
// only an online search needs is made when one first runs, so an answer T' holds costs no
// preparation.
class RepairContext {
 public:
  explicit RepairContext(const TransitionSystem& ts);
  ~RepairContext();
  const TransitionSystem& ts() const { return ts_; }
  // The agent's operators, and one flag per operator of the task: whether it is the agent's.
  const std::vector<int>& agent_ops() const;
  const std::vector<char>& agent_mask() const { return agent_mask_; }
  const ObservationReader& observations() const { return observations_; }
  // The task's atoms by their text (reactive/tprime/atom_index.h): stored, or built once.
  const AtomIndex& atoms() const { return *atoms_; }
  // The online search's heuristic over the agent's operators (scratch state inside).
  KernelDistance& distance() const;
  const MatchTree& successors() const;
  // The team of T''s options (who owns which operator), made once: a helper's answer needs
  // it at every request, and finding the owners reads every operator's name.
  const Team& team() const;
  // T''s stored recoveries by kernel (reactive/tprime/recovery_index.h): stored in a binary
  // T', else built on first use.
  const MatchTree& recoveries() const;
  // The second situation's seeds by step and changed variable (stored, or made once).
  const Column<long long>& seed_index() const;

 private:
  const TransitionSystem& ts_;
  std::vector<char> agent_mask_;
  std::shared_ptr<const AtomIndex> atoms_;
  mutable std::once_flag agent_ops_made_;
  mutable std::vector<int> agent_ops_;
  ObservationReader observations_;
  mutable std::once_flag distance_made_, successors_made_;
  mutable std::unique_ptr<KernelDistance> distance_;
  mutable std::shared_ptr<const MatchTree> successors_;
  mutable std::once_flag team_made_;
  mutable std::unique_ptr<Team> team_;
  mutable std::once_flag recoveries_made_;
  mutable std::shared_ptr<const MatchTree> recoveries_;
  mutable std::once_flag seed_index_made_;
  mutable Column<long long> seed_index_;
};

// Throws UsageError for a step outside the plan or `--rejoin next` without a step.
RepairAnswer repair(const RepairContext& context, const RepairQuery& query);

// The operators a recovery from the query's state may use (per operator of T''s task): the
// agent's own, less those the observation rules out (a static fact observed false), the
// query's excluded ones and the failed step's. A replan uses these too.
std::vector<char> allowed_operators(const RepairContext& context, const RepairQuery& query);

// The answer leads back onto the plan (on-plan, repaired, repaired online), and the plan
// step it rejoins at (an on-plan answer may give only its on_plan_step).
bool back_on_plan(const RepairAnswer& answer);
int rejoin_step(const RepairAnswer& answer);

}  // namespace mars::reactive
