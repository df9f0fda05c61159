#include "reactive/tprime/render.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::reactive {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

// The states drawn: all plan states; then every exogenous state and the no-effect states
// next to the plan, each with its stored recovery path; then the rest in id order.
std::vector<bool> kept_states(const TransitionSystem& ts, int max_states) {
  std::vector<bool> keep(ts.num_states(), false);
  int kept = 0;
  auto add = [&](int id) {
    if (!keep[id] && kept < max_states) keep[id] = true, ++kept;
  };
  for (int id : ts.plan_state_ids) keep[id] = true, ++kept;
  std::vector<bool> next_to_plan(ts.num_states(), false);
  ts.for_each_transition([&](int from, int to, int) {
    if (ts.kind_of(from) == StateKind::Plan) next_to_plan[to] = true;
  });
  for (int id = 0; id < ts.num_states(); ++id) {
    const bool wanted = ts.kind_of(id) == StateKind::Exogenous ||
                        (ts.kind_of(id) == StateKind::NoEffect && next_to_plan[id]);
    if (!wanted || keep[id] || kept + 1 > max_states) continue;
    add(id);
    for (int s = ts.next_state[id]; s >= 0 && kept < max_states; s = ts.next_state[s]) add(s);
  }
  for (int id = 0; id < ts.num_states(); ++id) add(id);
  return keep;
}

std::string state_name(const TransitionSystem& ts, int id) {
  for (int i = 0; i <= ts.plan_length(); ++i)
    if (ts.plan_state_ids[i] == id) return fmt::format("s{}", i);
  return fmt::format("x{}", id);
}

// What makes a state different: the changed fluent of an exogenous state, or the fluents
// that differ from its step's plan state (at most two shown).
std::string difference(const TransitionSystem& ts, int id) {
  const auto& values = [&](int var) -> const std::vector<std::string>& {
    return ts.task().variables[var].values;
  };
  const std::vector<int> plan = ts.state(ts.plan_state_ids[ts.step[id]]);
  const std::vector<int> state = ts.state(id);
  std::vector<std::string> parts;
  int shown = 0, differ = 0;
  for (int var = 0; var < ts.task().num_variables(); ++var) {
    if (plan[var] == state[var]) continue;
    ++differ;
    if (shown++ < 2) parts.push_back(sas::value_name_to_pddl(values(var)[state[var]]));
  }
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "\\n") + escape(p);
  if (differ > 2) out += fmt::format("\\n(+{} more)", differ - 2);
  return out;
}

std::string action_label(const TransitionSystem& ts, int op) {
  return escape(ts.task().operators[op].name);
}

}  // namespace

std::string render_dot(const TransitionSystem& ts, const RenderOptions& options) {
  const std::vector<bool> keep = kept_states(ts, options.max_states);
  std::string out =
      "digraph ts {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=11];\n"
      "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  // The plan runs left to right in one straight row (one group, heavy edges); the other
  // states hang around it.
  for (int i = 0; i <= ts.plan_length(); ++i) {
    const int id = ts.plan_state_ids[i];
    if (state_name(ts, id) != fmt::format("s{}", i)) continue;  // a repeated plan state
    out += fmt::format(
        "  s{} [group=plan, shape=doublecircle, style=filled, fillcolor=\"#cfe8cf\", "
        "label=\"s{}{}\"];\n",
        i, i, i == ts.plan_length() ? "\\n(goal)" : "");
  }
  int hidden = 0;
  for (int id = 0; id < ts.num_states(); ++id) {
    if (ts.kind_of(id) == StateKind::Plan) continue;
    if (!keep[id]) {
      ++hidden;
      continue;
    }
    const std::string tail = ts.cost_to_go[id] == kNoPath
                                 ? "\\nno recovery"
                                 : fmt::format("\\nto go {}", ts.cost_to_go[id]);
    switch (ts.kind_of(id)) {
      case StateKind::NoEffect:
        out += fmt::format(
            "  x{} [shape=ellipse, style=dashed, color=\"#1f5fbf\", "
            "label=\"x{} (no effect at s{})\\n{}{}\"];\n",
            id, id, ts.step[id], difference(ts, id), tail);
        break;
      case StateKind::Exogenous:
        out += fmt::format(
            "  x{} [shape=box, style=\"filled,rounded\", fillcolor=\"#f8d0c8\", "
            "color=\"#b22222\", label=\"x{} (exogenous at s{})\\n{}{}\"];\n",
            id, id, ts.step[id], difference(ts, id), tail);
        break;
      default:
        out += fmt::format(
            "  x{} [shape=ellipse, color=\"#777777\", fontcolor=\"#444444\", "
            "label=\"x{}\\n{}{}\"];\n",
            id, id, difference(ts, id), tail);
        break;
    }
  }
  ts.for_each_transition([&](int from, int to, int op) {
    const Transition t{from, to, op};
    if (!keep[t.from] || !keep[t.to]) return;
    const bool plan_edge = ts.kind_of(t.from) == StateKind::Plan &&
                           ts.kind_of(t.to) == StateKind::Plan &&
                           std::any_of(ts.plan.operators.begin(), ts.plan.operators.end(),
                                       [&](int op) { return op == t.op; });
    const bool best = ts.next_op[t.from] == t.op && ts.next_state[t.from] == t.to;
    out += fmt::format("  {} -> {} [label=\"{}\"{}];\n", state_name(ts, t.from),
                       state_name(ts, t.to), action_label(ts, t.op),
                       plan_edge ? ", penwidth=2.5, weight=20"
                       : best    ? ", color=\"#1f5fbf\""
                                 : ", color=\"#999999\"");
  });
  // A state back on the plan by its kernel (not equal to the plan state): a dotted link.
  for (int id = 0; id < ts.num_states(); ++id) {
    const int i = ts.on_plan_step[id];
    if (!keep[id] || ts.kind_of(id) == StateKind::Plan || i < 0) continue;
    out += fmt::format(
        "  x{} -> s{} [style=dotted, arrowhead=none, color=\"#2e8b57\", "
        "fontcolor=\"#2e8b57\", label=\"has K{}\"];\n",
        id, i, i);
  }
  if (hidden > 0)
    out += fmt::format(
        "  hidden [shape=note, label=\"{} more states not drawn\\n(--max-states)\"];\n", hidden);
  out += "}\n";
  return out;
}

std::string render_text(const TransitionSystem& ts, const RenderOptions& options) {
  const std::vector<bool> keep = kept_states(ts, options.max_states);
  std::string out =
      fmt::format("T': {} states, {} transitions, plan of {} steps (cost {})\n", ts.num_states(),
                  ts.num_transitions(), ts.plan_length(), ts.plan.cost);
  out += "plan:\n";
  for (int i = 0; i < ts.plan_length(); ++i)
    out += fmt::format("  s{} --{}--> s{}\n", i,
                       planner::pddl_action(ts.task().operators[ts.plan.operators[i]].name), i + 1);
  out += "kernels:\n";
  for (int i = 0; i <= ts.plan_length(); ++i) {
    out += fmt::format("  K{}:", i);
    for (const sas::Fact& f : ts.kernels[i])
      out += " " + sas::value_name_to_pddl(ts.task().variables[f.var].values[f.value]);
    out += "\n";
  }
  out += "states:\n";
  int hidden = 0;
  for (int id = 0; id < ts.num_states(); ++id) {
    if (!keep[id]) {
      ++hidden;
      continue;
    }
    out +=
        fmt::format("  {} [{} @ s{}]", state_name(ts, id), kind_name(ts.kind_of(id)), ts.step[id]);
    if (ts.kind_of(id) != StateKind::Plan) out += " " + difference(ts, id);
    if (ts.cost_to_go[id] == kNoPath) {
      out += "  no recovery\n";
    } else if (ts.next_op[id] < 0) {
      out += fmt::format("  on plan at s{}\n", ts.rejoin_step[id]);
    } else {
      out += fmt::format("  next {} -> {}, rejoins s{}, cost to go {}\n",
                         planner::pddl_action(ts.task().operators[ts.next_op[id]].name),
                         state_name(ts, ts.next_state[id]), ts.rejoin_step[id], ts.cost_to_go[id]);
    }
  }
  for (std::size_t p = 0; p < out.size(); ++p)
    if (out.compare(p, 2, "\\n") == 0) out.replace(p, 2, ", ");
  if (hidden > 0) out += fmt::format("({} more states not listed; --max-states)\n", hidden);
  return out;
}

}  // namespace mars::reactive
