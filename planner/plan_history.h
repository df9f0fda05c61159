// How the plan `mars plan` answers with came to be: each phase (a search, action
// elimination, a plan-neighbourhood search) with its plan's cost and the best cost after
// it, and which phase found the best plan. A listener hears of every better plan as soon
// as it is found, so `mars plan --anytime` can write it out at once.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "planner/plan.h"

namespace mars::planner {

class PlanHistory {
 public:
  using Listener = std::function<void(const Plan& best, const PlanHistory& history)>;
  explicit PlanHistory(Listener listener = {}) : listener_(std::move(listener)) {}

  // Records a phase that ended now with `plan` (none: it found no plan), described by
  // `detail` (an object, e.g. {"weight": 5}). A plan cheaper than the best so far (or as
  // cheap and shorter) becomes the best, and the listener hears of it. Returns whether it did.
  bool record(const std::string& phase, const std::optional<Plan>& plan,
              nlohmann::json detail = nlohmann::json::object());
  const std::optional<Plan>& best() const { return best_; }
  // The phase that found the best plan; empty when there is none.
  const std::string& found_by() const { return found_by_; }
  // [{"phase", "cost" (of its own plan, null when none), "best_cost", "length" (of the best),
  //   "time_s" (when it ended, from the history's creation), "cpu_s" (the thread's CPU time
  //   then, from the same moment: what improvement budgets count), ...detail}]
  const nlohmann::json& phases() const { return phases_; }
  double elapsed_seconds() const { return timer_.seconds(); }

 private:
  Listener listener_;
  Timer timer_;
  double cpu_start_s_ = thread_cpu_seconds();
  std::optional<Plan> best_;
  std::string found_by_;
  nlohmann::json phases_ = nlohmann::json::array();
};

}  // namespace mars::planner
