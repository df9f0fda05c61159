#include "planner/plan_history.h"

namespace mars::planner {

bool PlanHistory::record(const std::string& phase, const std::optional<Plan>& plan,
                         nlohmann::json detail) {
  const bool better =
      plan && (!best_ || plan->cost < best_->cost ||
               (plan->cost == best_->cost && plan->operators.size() < best_->operators.size()));
  if (better) {
    best_ = plan;
    found_by_ = phase;
  }
  nlohmann::json entry = {{"phase", phase}};
  entry["cost"] = plan ? nlohmann::json(plan->cost) : nlohmann::json(nullptr);
  entry["best_cost"] = best_ ? nlohmann::json(best_->cost) : nlohmann::json(nullptr);
  entry["length"] = best_ ? nlohmann::json(best_->operators.size()) : nlohmann::json(nullptr);
  entry["time_s"] = timer_.seconds();
  entry["cpu_s"] = thread_cpu_seconds() - cpu_start_s_;
  if (detail.is_object()) entry.update(detail);
  phases_.push_back(std::move(entry));
  if (better && listener_) listener_(*best_, *this);
  return better;
}

}  // namespace mars::planner
