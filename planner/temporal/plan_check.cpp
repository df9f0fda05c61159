#include "planner/temporal/plan_check.h"

#include <fmt/format.h>

#include <algorithm>

#include "planner/plan.h"

namespace mars::planner::temporal {
namespace {

constexpr double kSameTime = 1e-9;
constexpr double kDurationSlack = 1e-6;

struct Happening {
  double time;
  int op;
  int step;
  bool end;
};

std::string name_of(const SnapActions& snaps, const Happening& h) {
  return snaps.task().operators[h.op].name;
}

PlanCheck fail(double time, std::string reason) { return {false, std::move(reason), time}; }

}  // namespace

PlanCheck check_plan(const SnapActions& snaps, const TemporalPlan& plan) {
  const sas::Task& task = snaps.task();
  std::vector<Happening> happenings;
  for (int i = 0; i < plan.num_actions(); ++i) {
    const TemporalStep& s = plan.steps[i];
    if (s.op < 0 || s.op >= task.num_operators() || snaps.action_of(s.op) != s.action ||
        (s.action >= 0 && snaps.kind(s.op) != SnapKind::Start) ||
        (s.action < 0 && snaps.kind(s.op) != SnapKind::Instant))
      return fail(s.start, fmt::format("step {}: not an action of the task", i + 1));
    if (!(s.start >= 0)) return fail(s.start, fmt::format("step {}: starts before 0", i + 1));
    happenings.push_back({s.start, s.op, i, false});
    if (s.action < 0) continue;
    const sas::DurativeAction& a = snaps.action(s.action);
    if (s.duration < a.min_duration - kDurationSlack ||
        s.duration > a.max_duration + kDurationSlack)
      return fail(s.start, fmt::format("step {} ({}): duration {} outside [{}, {}]", i + 1, a.name,
                                       s.duration, a.min_duration, a.max_duration));
    happenings.push_back({s.end(), a.end_operator, i, true});
  }
  std::stable_sort(happenings.begin(), happenings.end(),
                   [](const Happening& a, const Happening& b) { return a.time < b.time; });
  // Interfering happenings: never at one time, never closer than epsilon.
  for (std::size_t i = 0; i < happenings.size(); ++i)
    for (std::size_t j = i + 1; j < happenings.size(); ++j) {
      const double gap = happenings[j].time - happenings[i].time;
      if (gap >= plan.epsilon - kSameTime) break;
      if (happenings[i].step == happenings[j].step) continue;
      if (!snaps.interfere(happenings[i].op, happenings[j].op)) continue;
      return fail(happenings[j].time,
                  gap <= kSameTime
                      ? fmt::format("'{}' and '{}' interfere and happen at the same time",
                                    name_of(snaps, happenings[i]), name_of(snaps, happenings[j]))
                      : fmt::format("'{}' and '{}' interfere and are {} apart (epsilon {})",
                                    name_of(snaps, happenings[i]), name_of(snaps, happenings[j]),
                                    gap, plan.epsilon));
    }
  std::vector<int> state = task.initial_state;
  std::vector<char> running(snaps.num_actions(), 0);
  for (std::size_t begin = 0; begin < happenings.size();) {
    std::size_t end = begin;
    while (end < happenings.size() && happenings[end].time - happenings[begin].time <= kSameTime)
      ++end;
    const double now = happenings[begin].time;
    // All of a time point's happenings see the state before it (they do not interfere).
    std::vector<int> next = state;
    for (std::size_t k = begin; k < end; ++k) {
      const Happening& h = happenings[k];
      const int action = snaps.action_of(h.op);
      if (h.end && !running[action])
        return fail(now, fmt::format("'{}' ends but does not run", name_of(snaps, h)));
      if (!h.end && action >= 0 && running[action])
        return fail(now, fmt::format("'{}' starts while it runs", name_of(snaps, h)));
      if (!is_applicable(task, state, h.op))
        return fail(now, fmt::format("'{}': a condition does not hold", name_of(snaps, h)));
      if (h.end && !snaps.invariant_holds(action, state))
        return fail(now, fmt::format("'{}': the over-all condition does not hold at its end",
                                     name_of(snaps, h)));
      for (const sas::Effect& e : task.operators[h.op].effects) {
        bool fires = true;
        for (const sas::Fact& c : e.conditions)
          if (state[c.var] != c.value) fires = false;
        if (fires) next[e.var] = e.value;
      }
    }
    for (std::size_t k = begin; k < end; ++k) {
      const int action = snaps.action_of(happenings[k].op);
      if (action >= 0) running[action] = happenings[k].end ? 0 : 1;
    }
    state = std::move(next);
    for (int a = 0; a < snaps.num_actions(); ++a)
      if (running[a] && !snaps.invariant_holds(a, state))
        return fail(now, fmt::format("the over-all condition of '{}' is broken while it runs",
                                     snaps.action(a).name));
    begin = end;
  }
  if (!satisfies_goal(task, state)) return fail(plan.makespan, "the goal does not hold at the end");
  return {};
}

}  // namespace mars::planner::temporal
