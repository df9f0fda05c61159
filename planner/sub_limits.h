// Limits for one part of a run: its own time budget (wall-clock and/or the thread's CPU
// time), never past the whole run's time limit nor its CPU budget, under the whole run's
// memory limit. Plan improvement and each search of the
// anytime planner get theirs, so the run's limit still ends the run.
#pragma once

#include <algorithm>
#include <optional>

#include "core/limits.h"

namespace mars::planner {

inline ResourceLimits limits_within(const ResourceLimits& outer, std::optional<double> seconds,
                                    std::optional<double> cpu_seconds = std::nullopt) {
  std::optional<double> time = seconds;
  if (const auto limit = outer.time_limit_seconds()) {
    const double left = std::max(0.0, *limit - outer.elapsed_seconds());
    time = time ? std::min(*time, left) : left;
  }
  ResourceLimits inner(time, outer.memory_limit_bytes());
  std::optional<double> cpu = cpu_seconds;
  if (const auto left = outer.thread_cpu_left()) cpu = cpu ? std::min(*cpu, *left) : *left;
  if (cpu) inner.limit_thread_cpu(*cpu);
  return inner;
}

}  // namespace mars::planner
