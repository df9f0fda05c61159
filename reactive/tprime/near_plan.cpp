#include "reactive/tprime/near_plan.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::reactive {

std::vector<long long> seed_keys(const TransitionSystem& ts) {
  const long long vars = ts.num_variables();
  std::vector<long long> keys;
  for (int id = 0; id < ts.num_states(); ++id)
    if (ts.kind_of(id) == StateKind::Exogenous && ts.changed_var[id] >= 0)
      keys.push_back(ts.step[id] * vars + ts.changed_var[id]);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

namespace {

// Why a state one variable from s_i is not a seed of T'.
std::string why_not_seeded(const TransitionSystem& ts, int i, int var, bool variable_seeded) {
  if (variable_seeded)
    return "T' seeds this variable at this step, but not this value: extend's state or time "
           "budget ran out before it, or the failure model has no event that gives it";
  if (i >= ts.plan_length()) return "the plan is done at this step: nothing is seeded there";
  if (ts.options.failures || ts.figures.failures.model)
    return "the failure model has no event that makes this change at this step";
  const int op = ts.plan.operators[i];
  if (!ts.options.team.empty()) {
    const std::span<const std::uint8_t> mask = ts.agent_mask.span();
    if (!mask.empty() && !mask[op]) return "this step is another agent's: its T' seeds it";
  }
  if (!ts.options.exogenous) return "extend ran with --no-exogenous: no second situation";
  if (ts.options.events == Events::Preconditions) {
    bool precondition = false;
    for (const sas::Fact& f : ts.view().preconditions(op))
      precondition = precondition || f.var == var;
    if (!precondition)
      return fmt::format(
          "the seeding changes the preconditions of the next action {} only (--events kernel "
          "seeds every variable of its kernel; --failures seeds a model's events)",
          pddl_action(ts.view(), op));
  }
  if (!ts.options.exogenous_predicates.empty())
    return "extend seeded only the predicates of --exogenous";
  return "extend's state or time budget ran out before this step's seeds";
}

}  // namespace

std::optional<NearPlan> near_plan_state(const TransitionSystem& ts, std::span<const int> state,
                                        std::optional<int> at_step, const Column<long long>& keys) {
  const planner::IntPacker& packer = *ts.packer;
  const int words = packer.num_words();
  std::vector<planner::PackedWord> packed(static_cast<std::size_t>(words), 0);
  packer.pack(std::vector<int>(state.begin(), state.end()), packed.data());
  std::optional<NearPlan> best;
  std::vector<int> values;
  for (int j = ts.plan_length(); j >= 0; --j) {
    const int id = ts.plan_state_ids[j];
    if (ts.state_check != nullptr) ts.state_check->touch(static_cast<std::size_t>(id));
    const planner::PackedWord* plan = ts.states->get(id);
    int differ = 0;
    for (int w = 0; w < words && differ <= 2; ++w) differ += plan[w] != packed[w];
    if (differ > 2) continue;  // more than two words apart: more than two variables
    ts.state(id, values);
    std::vector<int> changed;
    for (int v = 0; v < static_cast<int>(values.size()) && changed.size() <= 2; ++v)
      if (values[v] != state[v]) changed.push_back(v);
    if (changed.empty() || changed.size() > 2) continue;
    const bool better = !best || changed.size() < best->changed.size() ||
                        (changed.size() == best->changed.size() && at_step == j);
    if (better) best = NearPlan{j, std::move(changed), false, {}};
  }
  if (best && best->changed.size() == 1) {
    const long long key =
        best->step * static_cast<long long>(ts.num_variables()) + best->changed[0];
    std::size_t lo = 0, hi = keys.size();  // a binary search that reads only what it probes
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (keys[mid] < key)
        lo = mid + 1;
      else
        hi = mid;
    }
    best->variable_seeded = lo < keys.size() && keys[lo] == key;
    best->why = why_not_seeded(ts, best->step, best->changed[0], best->variable_seeded);
  }
  return best;
}

}  // namespace mars::reactive
