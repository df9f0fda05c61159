#include "reactive/tprime/seed_events.h"

namespace mars::reactive {

std::optional<EventExplanation> explain_state(const TransitionSystem& ts, int id,
                                              std::optional<int> expected_step) {
  if (id < 0 || id >= static_cast<int>(ts.seed_event.size()) || ts.seed_event[id] < 0)
    return std::nullopt;
  if (expected_step && *expected_step != ts.step[id]) return std::nullopt;
  EventExplanation out;
  out.step = ts.step[id];
  out.probability = static_cast<double>(ts.seed_ppt[id]) * 1e-12;
  // "(a x) (b y)": one event per parenthesised action.
  const std::string& label = ts.seed_labels[ts.seed_event[id]];
  for (std::size_t begin = label.find('('); begin != std::string::npos;) {
    const std::size_t end = label.find(')', begin);
    if (end == std::string::npos) break;
    out.events.push_back(label.substr(begin, end - begin + 1));
    begin = label.find('(', end);
  }
  return out;
}

}  // namespace mars::reactive
