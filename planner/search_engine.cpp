#include "planner/search_engine.h"

#include <algorithm>

#include "core/progress.h"

namespace mars::planner {

namespace {
std::vector<int> domain_sizes(const sas::Task& task) {
  std::vector<int> sizes;
  for (const sas::Variable& v : task.variables) sizes.push_back(v.domain_size());
  return sizes;
}
}  // namespace

SearchEngine::SearchEngine(const sas::Task& task, CostType cost_type)
    : task_(task),
      packer_(domain_sizes(task)),
      registry_(packer_),
      successors_(task),
      buffer_(packer_.num_words()) {
  for (const sas::Operator& op : task.operators) op_costs_.push_back(adapted_cost(op, cost_type));
}

StateId SearchEngine::successor_id(StateId parent, const std::vector<int>& values, int op) {
  const PackedWord* from = registry_.get(parent);
  std::copy(from, from + packer_.num_words(), buffer_.begin());
  for (const sas::Effect& effect : task_.operators[op].effects) {
    bool fires = true;
    for (const sas::Fact& c : effect.conditions)
      if (values[c.var] != c.value) {
        fires = false;
        break;
      }
    if (fires) packer_.set(buffer_.data(), effect.var, effect.value);
  }
  const auto [id, is_new] = registry_.insert(buffer_.data());
  if (is_new) info_.emplace_back();
  ++stats_.generated;
  return id;
}

StateId SearchEngine::initial_state_id() {
  packer_.pack(task_.initial_state, buffer_.data());
  const auto [id, is_new] = registry_.insert(buffer_.data());
  if (is_new) info_.emplace_back();
  return id;
}

bool SearchEngine::is_goal(const std::vector<int>& values) const {
  for (const sas::Fact& g : task_.goal)
    if (values[g.var] != g.value) return false;
  return true;
}

void SearchEngine::set_solution(StateId goal) {
  Plan plan;
  for (StateId s = goal; info_[s].parent >= 0; s = info_[s].parent)
    plan.operators.push_back(info_[s].op);
  std::reverse(plan.operators.begin(), plan.operators.end());
  for (int op : plan.operators) plan.cost += task_.operators[op].cost;
  plan_ = std::move(plan);
}

SearchResult Searcher::run(ResourceLimits& limits) {
  Timer timer;
  Timer since_report;
  SearchResult result;
  StepStatus status = StepStatus::InProgress;
  Timer since_check;
  while (status == StepStatus::InProgress) {
    // A step can take milliseconds (LM-cut on big tasks), so limits are read by the
    // clock (every 20 ms), not every so many calls.
    if (since_check.seconds() >= 0.02) {
      since_check.reset();
      const LimitHit hit = limits.check_now();
      if (hit != LimitHit::None) {
        result.status = hit == LimitHit::Time ? SearchStatus::OutOfTime : SearchStatus::OutOfMemory;
        break;
      }
    }
    status = step();
    if (since_report.seconds() >= 1.5) {
      since_report.reset();
      progress("{}, {:.1f}s, {} MB", progress_line(), timer.seconds(),
               current_rss_bytes() / (1024 * 1024));
    }
  }
  if (status == StepStatus::Solved) {
    result.status = SearchStatus::Solved;
    result.plan = plan();
  } else if (status == StepStatus::Failed) {
    result.status = complete() ? SearchStatus::Unsolvable : SearchStatus::Incomplete;
  }
  result.statistics = statistics();
  result.statistics.search_time_s = timer.seconds();
  result.statistics.peak_memory_bytes = peak_rss_bytes();
  progress("search finished: {}, {:.2f}s, peak {} MB", progress_line(),
           result.statistics.search_time_s, result.statistics.peak_memory_bytes / (1024 * 1024));
  return result;
}

}  // namespace mars::planner
