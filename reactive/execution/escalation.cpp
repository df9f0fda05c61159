#include "reactive/execution/escalation.h"

#include <algorithm>

namespace mars::reactive {

std::vector<Means> Escalation::next(const Discrepancy& d) {
  std::vector<Means> ladder;
  switch (d.kind) {
    case Discrepancy::Kind::NoEffect:
      ladder = {Means::Retry,    Means::AroundOrRetry, Means::AroundOrRetry,
                Means::GoAround, Means::AskOthers,     Means::Replan};
      break;
    case Discrepancy::Kind::Outside:
      ladder = {Means::Replan};
      break;
    case Discrepancy::Kind::Stall:
      // Nothing to go around and nothing to ask for: a plan from the world as it is.
      ladder = {Means::Replan};
      break;
    default:
      ladder = {Means::GoAround, Means::AskOthers, Means::Replan};
  }
  const int seen = strikes_[d.agent][d.key]++;
  // A replan that did not hold may be tried twice more (the world may have moved on);
  // then the agent gives up.
  constexpr int kReplansAtMost = 3;
  const int start = std::min<int>(seen, static_cast<int>(ladder.size()) - 1);
  if (seen >= static_cast<int>(ladder.size()) - 1 + kReplansAtMost) return {};
  return {ladder.begin() + start, ladder.end()};
}

void Escalation::progress(int agent) { strikes_[agent].clear(); }

}  // namespace mars::reactive
