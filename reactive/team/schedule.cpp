#include "reactive/team/schedule.h"

#include <algorithm>
#include <numeric>

namespace mars::reactive {
namespace {

// The variables an operator reads (preconditions, effect conditions) and writes.
void touched(const sas::Operator& op, std::vector<int>& reads, std::vector<int>& writes) {
  reads.clear();
  writes.clear();
  for (const sas::Fact& f : op.preconditions) reads.push_back(f.var);
  for (const sas::Effect& e : op.effects) {
    writes.push_back(e.var);
    for (const sas::Fact& f : e.conditions) reads.push_back(f.var);
  }
}

}  // namespace

Schedule schedule_plan(const sas::Task& task, const std::vector<int>& plan,
                       const std::vector<int>& owner) {
  const int n = static_cast<int>(plan.size());
  Schedule s;
  s.time.assign(n, 0);
  s.after.assign(n, {});
  s.waits.assign(n, {});
  const auto owner_of = [&](int step) { return owner.empty() ? -1 : owner[plan[step]]; };
  std::vector<int> last_of_agent;  // per agent: its last step so far, or -1
  // Per variable: the last step that wrote it, and the steps that read it since.
  std::vector<int> last_writer(task.num_variables(), kInitialState);
  std::vector<std::vector<int>> readers_since(task.num_variables());
  std::vector<int> reads, writes;
  for (int i = 0; i < n; ++i) {
    const sas::Operator& op = task.operators[plan[i]];
    touched(op, reads, writes);
    std::vector<int>& after = s.after[i];
    for (int var : reads)
      if (last_writer[var] != kInitialState) after.push_back(last_writer[var]);
    for (int var : writes) {
      if (last_writer[var] != kInitialState) after.push_back(last_writer[var]);
      for (int reader : readers_since[var])
        if (reader != i) after.push_back(reader);
    }
    const int agent = owner_of(i);
    if (agent >= 0) {
      if (agent >= static_cast<int>(last_of_agent.size())) last_of_agent.resize(agent + 1, -1);
      if (last_of_agent[agent] >= 0) after.push_back(last_of_agent[agent]);
      last_of_agent[agent] = i;
    }
    std::sort(after.begin(), after.end());
    after.erase(std::unique(after.begin(), after.end()), after.end());
    for (int j : after)
      if (agent < 0 || owner_of(j) != agent) s.waits[i].push_back(j);
    for (int j : after) s.time[i] = std::max(s.time[i], s.time[j] + 1);
    // Causal links: the producer of each precondition's value is the variable's last writer.
    for (const sas::Fact& f : op.preconditions) s.links.push_back({last_writer[f.var], i, f});
    for (int var : reads) readers_since[var].push_back(i);
    for (int var : writes) {
      last_writer[var] = i;
      readers_since[var].clear();
    }
    s.makespan = std::max(s.makespan, s.time[i] + 1);
  }
  for (const sas::Fact& g : task.goal) s.links.push_back({last_writer[g.var], kGoal, g});
  return s;
}

MonitorParameter monitor_of(const Schedule& schedule, const CausalLink& link) {
  MonitorParameter m;
  m.fact = link.fact;
  m.producer = link.producer;
  m.consumer = link.consumer;
  m.from = link.producer == kInitialState ? 0 : schedule.time[link.producer] + 1;
  m.to = link.consumer == kGoal ? schedule.makespan : schedule.time[link.consumer];
  return m;
}

std::vector<int> linearize(const Schedule& schedule, const std::vector<int>& plan,
                           bool reverse_within_time) {
  std::vector<int> order(plan.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (schedule.time[a] != schedule.time[b]) return schedule.time[a] < schedule.time[b];
    return reverse_within_time ? a > b : a < b;
  });
  std::vector<int> out;
  for (int i : order) out.push_back(plan[i]);
  return out;
}

}  // namespace mars::reactive
