#include "planner/temporal/ipc_text.h"

#include <fmt/format.h>

#include <cmath>

#include "planner/plan.h"

namespace mars::planner::temporal {
namespace {

int decimals(double epsilon) {
  int d = 3;
  for (double r = 0.001; r > time_resolution(epsilon) * (1 + 1e-9); r /= 10) ++d;
  return d;
}

}  // namespace

double written_time(double time, double epsilon) {
  return round_time(time, time_resolution(epsilon));
}

std::string step_action(const SnapActions& snaps, const TemporalStep& step) {
  if (step.action >= 0) return pddl_action(snaps.action(step.action).name);
  return pddl_action(snaps.task().operators[step.op].name);
}

std::string temporal_plan_to_ipc(const SnapActions& snaps, const TemporalPlan& plan) {
  const int d = decimals(plan.epsilon);
  std::string out;
  for (const TemporalStep& s : plan.steps) {
    out +=
        fmt::format("{:.{}f}: {}", written_time(s.start, plan.epsilon), d, step_action(snaps, s));
    if (s.action >= 0) out += fmt::format(" [{:.{}f}]", s.duration, d);
    out += "\n";
  }
  out += fmt::format("; makespan = {:.{}f}, {} actions\n",
                     written_time(plan.makespan, plan.epsilon), d, plan.num_actions());
  return out;
}

}  // namespace mars::planner::temporal
