// Drawing T' (the paper's Fig. 3): Graphviz dot with the plan states in a row and the
// extra states marked by how they arose, or a plain-text listing.
#pragma once

#include <string>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

struct RenderOptions {
  int max_states = 60;  // plan states always; then extra states in id order up to this total
};

std::string render_dot(const TransitionSystem& ts, const RenderOptions& options);
std::string render_text(const TransitionSystem& ts, const RenderOptions& options);

}  // namespace mars::reactive
