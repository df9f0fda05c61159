// Limits for one part of a run: its own time budget, never past the whole run's time
// limit, under the whole run's memory limit. Plan improvement and each search of the
// anytime planner get theirs, so the run's limit still ends the run.
#pragma once

#include <optional>

#include "core/limits.h"

namespace mars::planner {

inline ResourceLimits limits_within(const ResourceLimits& outer, std::optional<double> seconds) {
  std::optional<double> time = seconds;
  if (const auto limit = outer.time_limit_seconds()) {
    const double left = std::max(0.0, *limit - outer.elapsed_seconds());
    time = time ? std::min(*time, left) : left;
  }
  return ResourceLimits(time, outer.memory_limit_bytes());
}

}  // namespace mars::planner
