#include "sas/temporal_translate.h"

#include <map>

#include "core/progress.h"
#include "sas/temporal_task_json.h"
#include "sas/translate_lifted.h"

namespace mars::sas {

bool is_temporal(const pddl::Domain& domain) { return !domain.durative_actions.empty(); }

TemporalTranslation translate_temporal_task(const pddl::Domain& domain,
                                            const pddl::Problem& problem,
                                            const TranslateOptions& options,
                                            ResourceLimits& limits) {
  Timer timer;
  const lifted::Task lifted = lifted::normalize_temporal(domain, problem, options);
  detail::LiftedTranslation lowered = detail::translate_lifted(lifted, timer.seconds(), limits);
  TemporalTranslation out;
  out.figures = std::move(lowered.result.figures);
  out.proven_unsolvable = lowered.result.proven_unsolvable;
  out.unsolvable_reason = std::move(lowered.result.unsolvable_reason);
  TemporalTask& temporal = out.temporal;
  temporal.task = std::move(lowered.result.task);
  // Makespan unless the problem asks for something else (total-cost, or maximizing).
  temporal.minimize_makespan = !problem.metric || (problem.metric->minimize &&
                                                   pddl::is_total_time(problem.metric->expression));
  // Each ground durative action, in the order of its first start operator: every start
  // with every end (several when a condition was split into alternatives).
  std::map<int, std::pair<std::vector<int>, std::vector<int>>> snaps;  // instance -> starts, ends
  std::vector<int> order;
  std::size_t snap_operators = 0;
  for (std::size_t o = 0; o < lowered.snaps.size(); ++o) {
    const detail::SnapOperator& snap = lowered.snaps[o];
    if (snap.snap == lifted::Snap::None) continue;
    ++snap_operators;
    auto [it, fresh] = snaps.try_emplace(snap.instance);
    if (fresh) order.push_back(snap.instance);
    (snap.snap == lifted::Snap::Start ? it->second.first : it->second.second)
        .push_back(static_cast<int>(o));
  }
  for (int instance : order) {
    const auto& [starts, ends] = snaps[instance];
    for (int s : starts)
      for (int e : ends) {
        DurativeAction action;
        action.name = lowered.instance_name[instance];
        action.start_operator = s;
        action.end_operator = e;
        action.over_all = lowered.snaps[e].over_all;
        action.min_duration = action.max_duration = lowered.snaps[s].duration;
        temporal.actions.push_back(std::move(action));
      }
  }
  validate_temporal(temporal);
  verbose("translate: {} durative actions over {} snap operators, {} instantaneous operators",
          temporal.actions.size(), snap_operators, temporal.task.operators.size() - snap_operators);
  return out;
}

TemporalTask translate_temporal(const pddl::Domain& domain, const pddl::Problem& problem,
                                const TranslateOptions& options, ResourceLimits& limits) {
  return translate_temporal_task(domain, problem, options, limits).temporal;
}

}  // namespace mars::sas
