#include "planner/temporal/compressed_task.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace mars::planner::temporal {
namespace {

// Start then end as one operator, or nullopt when they do not compose: a conditional
// effect at the start (its end would see a state the start's conditions decide), an end
// condition or invariant the start's effects contradict or that contradicts the start's
// preconditions, or a conditional end effect on a variable the start sets.
std::optional<sas::Operator> compose(const SnapActions& snaps, const sas::DurativeAction& action) {
  const sas::Operator& start = snaps.task().operators[action.start_operator];
  const sas::Operator& end = snaps.task().operators[action.end_operator];
  std::map<int, int> pre;
  for (const sas::Fact& f : start.preconditions) pre[f.var] = f.value;
  std::map<int, int> after_start;  // the start's (unconditional) effects
  for (const sas::Effect& e : start.effects) {
    if (!e.conditions.empty()) return std::nullopt;
    after_start[e.var] = e.value;
  }
  // Conditions after the start: the end's and the invariant, regressed.
  std::map<int, int> later;
  auto need_later = [&](const sas::Fact& f) {
    const auto [it, fresh] = later.emplace(f.var, f.value);
    return fresh || it->second == f.value;
  };
  for (const sas::Fact& f : end.preconditions)
    if (!need_later(f)) return std::nullopt;
  for (const sas::Fact& f : action.over_all)
    if (!need_later(f)) return std::nullopt;
  for (const auto& [var, value] : later) {
    if (const auto s = after_start.find(var); s != after_start.end()) {
      if (s->second != value) return std::nullopt;
      continue;
    }
    const auto [it, fresh] = pre.emplace(var, value);
    if (!fresh && it->second != value) return std::nullopt;
  }
  sas::Operator op;
  op.name = action.name;
  for (const auto& [var, value] : pre) op.preconditions.push_back({var, value});
  std::map<int, int> effects = after_start;
  std::vector<sas::Effect> conditional;
  for (const sas::Effect& e : end.effects) {
    if (e.conditions.empty()) {
      effects[e.var] = e.value;
      continue;
    }
    if (after_start.count(e.var)) return std::nullopt;
    sas::Effect c{{}, e.var, e.value};
    bool fires = true;
    for (const sas::Fact& f : e.conditions) {
      if (const auto s = after_start.find(f.var); s != after_start.end()) {
        if (s->second != f.value) fires = false;
        continue;
      }
      c.conditions.push_back(f);
    }
    if (fires) conditional.push_back(std::move(c));
  }
  for (const auto& [var, value] : effects) op.effects.push_back({{}, var, value});
  for (sas::Effect& c : conditional) {
    if (effects.count(c.var)) continue;  // an unconditional end effect on it wins
    op.effects.push_back(std::move(c));
  }
  std::sort(op.effects.begin(), op.effects.end(), [](const sas::Effect& a, const sas::Effect& b) {
    return a.var != b.var ? a.var < b.var : a.conditions < b.conditions;
  });
  op.static_true = start.static_true;
  op.static_false = start.static_false;
  op.cost = std::max(1, static_cast<int>(std::ceil(action.min_duration - 1e-9)));
  return op;
}

}  // namespace

CompressedTask compress(const SnapActions& snaps) {
  CompressedTask out;
  out.task = snaps.task();
  out.task.operators.clear();
  out.task.use_metric = true;
  for (int a = 0; a < snaps.num_actions(); ++a) {
    std::optional<sas::Operator> op = compose(snaps, snaps.action(a));
    if (!op) {
      ++out.dropped;
      continue;
    }
    out.task.operators.push_back(std::move(*op));
    out.action.push_back(a);
    out.instant.push_back(-1);
  }
  for (int op = 0; op < snaps.num_operators(); ++op) {
    if (snaps.kind(op) != SnapKind::Instant) continue;
    sas::Operator copy = snaps.task().operators[op];
    copy.cost = std::max(1, copy.cost);
    out.task.operators.push_back(std::move(copy));
    out.action.push_back(-1);
    out.instant.push_back(op);
  }
  return out;
}

std::vector<int> expand_compressed(const CompressedTask& compressed, const SnapActions& snaps,
                                   const std::vector<int>& operators) {
  std::vector<int> sequence;
  for (const int op : operators) {
    const int a = compressed.action[op];
    if (a < 0) {
      sequence.push_back(compressed.instant[op]);
      continue;
    }
    sequence.push_back(snaps.action(a).start_operator);
    sequence.push_back(snaps.action(a).end_operator);
  }
  return sequence;
}

}  // namespace mars::planner::temporal
