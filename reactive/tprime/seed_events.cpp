#include "reactive/tprime/seed_events.h"

#include <sstream>

namespace mars::reactive {

std::optional<EventExplanation> explain_state(const TransitionSystem& ts, int id,
                                              std::optional<int> expected_step) {
  if (id < 0 || id >= static_cast<int>(ts.seed_event.size()) || ts.seed_event[id] < 0)
    return std::nullopt;
  if (expected_step && *expected_step != ts.step[id]) return std::nullopt;
  EventExplanation out;
  out.step = ts.step[id];
  out.probability = static_cast<double>(ts.seed_ppt[id]) * 1e-12;
  // "(a x)@0 (b y)@2": each event with the step it happened at.
  std::istringstream words(ts.seed_labels[ts.seed_event[id]]);
  std::string event;
  for (std::string word; words >> word;) {
    event += (event.empty() ? "" : " ") + word;
    const std::size_t at = word.rfind(")@");
    if (at == std::string::npos) continue;
    out.events.push_back(event.substr(0, event.size() - (word.size() - at - 1)));
    out.at_steps.push_back(std::stoi(word.substr(at + 2)));
    event.clear();
  }
  return out;
}

}  // namespace mars::reactive
