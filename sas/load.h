// The one entry point every command uses to get a SAS+ task from its inputs: a single
// `.sas` file is read as Fast Downward's output.sas; a domain and a problem file are parsed
// and translated. Callers never need to know which it was, except through `source`.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "sas/pddl_text.h"
#include "sas/task.h"
#include "sas/temporal_task.h"
#include "sas/translate.h"

namespace mars::sas {

struct LoadedTask {
  Task task;  // passes sas::validate; for a temporal task a copy of temporal->task
  // Set when the domain has durative actions (PDDL 2.1): the snap operators and the durative
  // actions over them (sas/temporal_translate.h). A .sas file is always classical.
  std::optional<TemporalTask> temporal;
  // True only when translation proved the goal unreachable (then `task` is the trivially
  // unsolvable task); `mars plan` exits 10 on it. Always false for a read .sas file.
  bool proven_unsolvable = false;
  // {"kind": "sas", "file": path} or
  // {"kind": "pddl", "domain": path, "problem": path, "domain_text": .., "problem_text": ..}
  nlohmann::json source;
  TranslationFigures figures;         // empty when read from a .sas file
  std::vector<std::string> warnings;  // parser warnings, already printed on stderr
};

// inputs = {TASK.sas} or {DOMAIN, PROBLEM}. Throws UsageError for any other number of
// inputs, InputError (exit 31, file:line located) for bad files, UnsupportedError (34).
LoadedTask load_task_inputs(const std::vector<std::string>& inputs, const TranslateOptions& options,
                            ResourceLimits& limits);

}  // namespace mars::sas
