#include "reactive/agents/relaxed_reach.h"

namespace mars::reactive {

std::vector<char> relaxed_reachable(const sas::Task& task, const std::vector<char>& allowed,
                                    const std::vector<int>& state,
                                    const std::vector<sas::Fact>& facts) {
  std::vector<std::vector<char>> reached(task.num_variables());
  for (int var = 0; var < task.num_variables(); ++var) {
    reached[var].assign(task.variables[var].values.size(), 0);
    reached[var][state[var]] = 1;
  }
  const auto holds = [&](const sas::Fact& f) { return reached[f.var][f.value] != 0; };
  std::vector<char> fired(task.num_operators(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int op = 0; op < task.num_operators(); ++op) {
      if (!allowed[op] || fired[op]) continue;
      const sas::Operator& o = task.operators[op];
      bool applicable = true;
      for (const sas::Fact& p : o.preconditions) applicable = applicable && holds(p);
      if (!applicable) continue;
      bool all_effects = true;
      for (const sas::Effect& e : o.effects) {
        bool conditions = true;
        for (const sas::Fact& c : e.conditions) conditions = conditions && holds(c);
        if (!conditions) {
          all_effects = false;
          continue;
        }
        if (!reached[e.var][e.value]) {
          reached[e.var][e.value] = 1;
          changed = true;
        }
      }
      fired[op] = all_effects;
    }
  }
  std::vector<char> out;
  for (const sas::Fact& f : facts) out.push_back(holds(f));
  return out;
}

}  // namespace mars::reactive
