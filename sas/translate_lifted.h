// The translation after normalization (grounding, invariants, variables, operators,
// simplification), shared by the classical entry point (sas/translate.h) and the temporal
// one (sas/temporal_translate.h). Internal to sas/.
#pragma once

#include <vector>

#include "core/limits.h"
#include "sas/lifted.h"
#include "sas/translate.h"

namespace mars::sas::detail {

// What the task's operator of the same index is in a temporal task: a snap of the ground
// durative action `instance` (start and end share it), or an instantaneous action.
struct SnapOperator {
  lifted::Snap snap = lifted::Snap::None;
  int instance = -1;
  double duration = 0;
  std::vector<Fact> over_all;  // End: sorted by var
};

struct LiftedTranslation {
  TranslationResult result;
  std::vector<SnapOperator> snaps;         // one per operator of result.task
  std::vector<std::string> instance_name;  // "navigate rover0 waypoint1 waypoint2"
};

// `normalize_seconds` is recorded as the first phase.
LiftedTranslation translate_lifted(const lifted::Task& lifted, double normalize_seconds,
                                   ResourceLimits& limits);

}  // namespace mars::sas::detail
