#include "reactive/execution/plan_progress.h"

#include <algorithm>

namespace mars::reactive {

PlanProgress::PlanProgress(const sas::Task& task, const std::vector<int>& plan,
                           const std::vector<int>& owner)
    : plan_(plan),
      owner_(owner),
      schedule_(schedule_plan(task, plan, owner)),
      done_(plan.size(), 0) {}

int PlanProgress::done_count() const {
  return static_cast<int>(std::count(done_.begin(), done_.end(), 1));
}

bool PlanProgress::done_first() const {
  int i = 0;
  while (i < steps() && done_[i]) ++i;
  for (; i < steps(); ++i)
    if (done_[i]) return false;
  return true;
}

int PlanProgress::next_step(int agent) const {
  for (int i = 0; i < steps(); ++i)
    if (!done_[i] && agent_of_step(i) == agent) return i;
  return -1;
}

bool PlanProgress::free(int step) const {
  for (int j : schedule_.after[step])
    if (!done_[j]) return false;
  return true;
}

int PlanProgress::blocker(int step) const {
  const auto first_not_done = [&](int s) {
    for (int j : schedule_.after[s])
      if (!done_[j]) return j;
    return -1;
  };
  int at = first_not_done(step);
  while (at >= 0 && !free(at)) at = first_not_done(at);
  return at;
}

std::vector<int> PlanProgress::remaining() const {
  std::vector<int> out;
  for (int i = 0; i < steps(); ++i)
    if (!done_[i]) out.push_back(i);
  return out;
}

std::vector<CausalLink> PlanProgress::open_links(int agent, bool goals) const {
  std::vector<CausalLink> out;
  for (const CausalLink& link : schedule_.links) {
    const bool produced = link.producer == kInitialState || done_[link.producer];
    if (!produced) continue;
    if (link.consumer == kGoal) {
      const int producer_agent = link.producer == kInitialState ? -1 : agent_of_step(link.producer);
      if (goals && (producer_agent == agent || (producer_agent < 0 && agent == 0)))
        out.push_back(link);
      continue;
    }
    if (!done_[link.consumer] && agent_of_step(link.consumer) == agent) out.push_back(link);
  }
  return out;
}

}  // namespace mars::reactive
