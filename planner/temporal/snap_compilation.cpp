#include "planner/temporal/snap_compilation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace mars::planner::temporal {
namespace {

struct Invariant {
  int action;
  int value;
};

// `op` with the running variables, or nullopt when its conditions contradict each other.
std::optional<sas::Operator> compile(const SnapActions& snaps, int op, int running_base,
                                     const std::vector<std::vector<Invariant>>& by_var) {
  const sas::Operator& source = snaps.task().operators[op];
  const SnapKind kind = snaps.kind(op);
  const int action = snaps.action_of(op);
  std::map<int, int> pre;
  auto need = [&](int var, int value) {
    const auto [it, fresh] = pre.emplace(var, value);
    return fresh || it->second == value;
  };
  for (const sas::Fact& f : source.preconditions)
    if (!need(f.var, f.value)) return std::nullopt;
  std::map<int, int> sets;  // unconditional effects
  for (const sas::Effect& e : source.effects)
    if (e.conditions.empty()) sets[e.var] = e.value;
  if (kind == SnapKind::Start) {
    if (!need(running_base + action, 0)) return std::nullopt;
    // Its own invariant from just after the start: regressed through the start's effects.
    for (const sas::Fact& f : snaps.action(action).over_all) {
      if (const auto s = sets.find(f.var); s != sets.end()) {
        if (s->second != f.value) return std::nullopt;
      } else if (!need(f.var, f.value)) {
        return std::nullopt;
      }
    }
  } else if (kind == SnapKind::End) {
    if (!need(running_base + action, 1)) return std::nullopt;
    for (const sas::Fact& f : snaps.action(action).over_all)
      if (!need(f.var, f.value)) return std::nullopt;
  }
  // Whatever invariant an effect could break (conditional ones too): that action idle.
  for (const sas::Effect& e : source.effects)
    for (const Invariant& inv : by_var[e.var]) {
      if (inv.value == e.value || inv.action == action) continue;
      if (!need(running_base + inv.action, 0)) return std::nullopt;
    }
  sas::Operator out;
  out.name = source.name;
  for (const auto& [var, value] : pre) out.preconditions.push_back({var, value});
  out.effects = source.effects;
  if (kind != SnapKind::Instant)
    out.effects.push_back({{}, running_base + action, kind == SnapKind::Start ? 1 : 0});
  std::sort(out.effects.begin(), out.effects.end(), [](const sas::Effect& a, const sas::Effect& b) {
    return a.var != b.var ? a.var < b.var : a.conditions < b.conditions;
  });
  out.static_true = source.static_true;
  out.static_false = source.static_false;
  out.cost =
      kind == SnapKind::Start
          ? std::max(1, static_cast<int>(std::ceil(snaps.action(action).min_duration - 1e-9)))
          : 1;
  return out;
}

}  // namespace

SnapCompilation compile_snaps(const SnapActions& snaps) {
  SnapCompilation out;
  out.task = snaps.task();
  out.task.operators.clear();
  out.task.use_metric = true;
  const int base = out.task.num_variables();
  for (int a = 0; a < snaps.num_actions(); ++a) {
    out.task.variables.push_back({"var" + std::to_string(base + a),
                                  -1,
                                  {"NegatedAtom running(" + std::to_string(a) + ")",
                                   "Atom running(" + std::to_string(a) + ")"}});
    out.task.initial_state.push_back(0);
    out.task.goal.push_back({base + a, 0});
  }
  std::vector<std::vector<Invariant>> by_var(base);
  for (int a = 0; a < snaps.num_actions(); ++a)
    for (const sas::Fact& f : snaps.action(a).over_all) by_var[f.var].push_back({a, f.value});
  for (int op = 0; op < snaps.num_operators(); ++op) {
    std::optional<sas::Operator> compiled = compile(snaps, op, base, by_var);
    if (!compiled) continue;
    out.task.operators.push_back(std::move(*compiled));
    out.snap_op.push_back(op);
  }
  return out;
}

}  // namespace mars::planner::temporal
