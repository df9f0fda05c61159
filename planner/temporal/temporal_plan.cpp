#include "planner/temporal/temporal_plan.h"

#include <algorithm>
#include <cmath>

#include "planner/temporal/partial_plan.h"

namespace mars::planner::temporal {
double round_time(double t, double round_to) {
  if (round_to <= 0) return t;
  // Divided by the whole number of steps per unit: the double nearest to k / 1000 (times
  // round_to would be off in the last digits, and JSON would show them).
  const double per_unit = std::round(1 / round_to);
  return std::round(t * per_unit) / per_unit;
}

double time_resolution(double epsilon) {
  double resolution = 0.001;
  while (resolution > 1e-9 && epsilon < resolution * (1 - 1e-9)) resolution /= 10;
  return resolution;
}

std::optional<TemporalPlan> schedule(const SnapActions& snaps, const std::vector<int>& sequence,
                                     double epsilon, double round_to,
                                     const std::vector<int>* owner) {
  PartialPlan partial(snaps, epsilon, owner);
  for (const int op : sequence)
    if (!partial.append(op)) return std::nullopt;
  if (partial.num_running() > 0) return std::nullopt;
  TemporalPlan plan;
  plan.epsilon = epsilon;
  plan.snaps = sequence;
  for (int step = 0; step < partial.size(); ++step) {
    const int op = partial.op(step);
    const SnapKind kind = snaps.kind(op);
    if (kind == SnapKind::End) continue;
    TemporalStep s;
    s.op = op;
    s.start = round_time(partial.time(step), round_to);
    if (kind == SnapKind::Start) {
      s.action = snaps.action_of(op);
      const double end = round_time(partial.time(partial.partner(step)), round_to);
      const sas::DurativeAction& a = snaps.action(s.action);
      // The network's end time, unless rounding moved it off the allowed durations.
      s.duration = std::clamp(end - s.start, a.min_duration, a.max_duration);
    }
    plan.steps.push_back(s);
  }
  std::stable_sort(plan.steps.begin(), plan.steps.end(),
                   [](const TemporalStep& a, const TemporalStep& b) { return a.start < b.start; });
  for (const TemporalStep& s : plan.steps) plan.makespan = std::max(plan.makespan, s.end());
  return plan;
}

std::vector<int> happenings_in_time_order(const SnapActions& snaps, const TemporalPlan& plan) {
  struct Happening {
    double time;
    int rank;  // ends (0) before starts and instants (1) at the same time
    int index;
    int op;
  };
  std::vector<Happening> all;
  for (int i = 0; i < plan.num_actions(); ++i) {
    const TemporalStep& s = plan.steps[i];
    all.push_back({s.start, 1, i, s.op});
    if (s.action >= 0) all.push_back({s.end(), 0, i, snaps.action(s.action).end_operator});
  }
  std::stable_sort(all.begin(), all.end(), [](const Happening& a, const Happening& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.index < b.index;
  });
  std::vector<int> ops;
  for (const Happening& h : all) ops.push_back(h.op);
  return ops;
}

}  // namespace mars::planner::temporal
