// The paper's order, made to progress: the same failure again, with no step of the agent
// done since, moves up from retrying to going around (T', then a bounded online search), to
// asking the other agents, to replanning; past that the agent gives up, so no state of the
// loop repeats forever. An action without effect is tried again, then gone around (or, when
// nothing goes around it, tried again) twice, before anyone else is asked.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "reactive/execution/monitor.h"

namespace mars::reactive {

// AroundOrRetry: go around an action that did nothing; when nothing goes around it within
// the bounds, run it again: an action that fails at random rarely fails three times.
enum class Means { Retry, GoAround, AroundOrRetry, AskOthers, Replan };

class Escalation {
 public:
  // The means to try for `d`, cheapest first: for a failure seen before (same key, no
  // progress since), the cheaper ones that did not hold are left out. Empty: give up.
  std::vector<Means> next(const Discrepancy& d);
  // A step of `agent` ran as expected: its failures start from the bottom again.
  void progress(int agent);

 private:
  std::map<int, std::map<std::string, int>> strikes_;  // per agent, per failure key
};

}  // namespace mars::reactive
