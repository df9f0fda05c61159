#include "reactive/failures/mutex_groups.h"

namespace mars::reactive {

bool keeps_mutex_groups(const sas::Task& task, const std::vector<int>& state, int var, int value) {
  for (const sas::MutexGroup& group : task.mutex_groups) {
    bool touched = false;
    int before = 0, after = 0;
    for (const sas::Fact& f : group.facts) {
      touched |= f.var == var;
      before += state[f.var] == f.value;
      after += (f.var == var ? value : state[f.var]) == f.value;
    }
    if (!touched) continue;
    if (after > 1) return false;
    if (group.facts.size() >= 2 && before == 1 && after != 1) return false;
  }
  return true;
}

}  // namespace mars::reactive
