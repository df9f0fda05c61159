// Repair queries on T' (the paper's section 3.2, and past it): locate the observed state,
// then walk the stored recovery, search the stored graph under the caller's constraints,
// search online to the nearest kernel, or replan — and say which of these answered.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reactive/transition_system.h"

namespace mars::reactive {

enum class RepairStatus { OnPlan, Repaired, RepairedOnline, Replanned, NeedsHelp };
const char* status_name(RepairStatus status);

struct RepairQuery {
  std::vector<int> state;          // the observed state, one value per variable
  std::optional<int> failed_step;  // a_N failed: do not start the recovery with a_N
  Rejoin rejoin = Rejoin::Any;     // back at the next plan state only, or any later one
  long long online_budget = 20000; // expansions of the online search
  bool replan = false;             // fall back to the planner from the state
  std::optional<double> replan_time_limit_s;
};

struct RepairAnswer {
  RepairStatus status = RepairStatus::NeedsHelp;
  int state_id = -1;        // the state in T', or -1
  int on_plan_step = -1;    // the highest step whose kernel (or state) the state has
  std::vector<int> recovery;
  long long recovery_cost = 0;
  int resume_step = -1;     // back on the plan at s_j: the plan goes on with step j+1
  long long expanded = 0;   // states expanded by the graph or online search
  bool budget_hit = false;
  std::string reason;       // for needs-help
  nlohmann::json replan_search;  // planner statistics when it replanned
};

// What a repair needs besides T' itself, built once after loading.
class RepairContext {
 public:
  explicit RepairContext(const TransitionSystem& ts);
  const TransitionSystem& ts() const { return ts_; }
  const std::vector<int>& agent_ops() const { return agent_ops_; }
  // Outgoing transitions of a state, as indices into ts.transitions.
  std::span<const int> out_edges(int state) const {
    return {out_.data() + out_start_[state],
            static_cast<std::size_t>(out_start_[state + 1] - out_start_[state])};
  }

 private:
  const TransitionSystem& ts_;
  std::vector<int> agent_ops_;
  std::vector<int> out_start_;
  std::vector<int> out_;
};

// Throws UsageError for a failed step outside 1 .. n.
RepairAnswer repair(const RepairContext& context, const RepairQuery& query);

// The answer as the JSON `mars repair` prints (without timings).
nlohmann::json answer_to_json(const TransitionSystem& ts, const RepairQuery& query,
                              const RepairAnswer& answer);

}  // namespace mars::reactive
