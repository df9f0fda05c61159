// The one entry point every command uses to get a SAS+ task from its inputs: a single
// `.sas` file is read as Fast Downward's output.sas; a domain and a problem file are parsed
// and translated. Callers never need to know which it was, except through `source`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/limits.h"
#include "sas/task.h"
#include "sas/translate.h"

namespace mars::sas {

struct LoadedTask {
  Task task;  // passes sas::validate
  // True only when translation proved the goal unreachable (then `task` is the trivially
  // unsolvable task); `mars plan` exits 10 on it. Always false for a read .sas file.
  bool proven_unsolvable = false;
  // {"kind": "sas", "file": path} or
  // {"kind": "pddl", "domain": path, "problem": path, "domain_text": .., "problem_text": ..}
  nlohmann::json source;
  TranslationFigures figures;         // empty when read from a .sas file
  std::vector<std::string> warnings;  // parser warnings, already printed on stderr
};

// The PDDL a task was translated from, as plan.json and ts.json carry it (empty when the
// task came from a .sas file).
struct PddlText {
  std::string domain_file, problem_file;  // paths, for messages
  std::string domain, problem;            // the texts
  bool present() const { return !domain.empty() && !problem.empty(); }
};
// From a LoadedTask::source (or plan.json "source"); empty when it holds no texts.
PddlText pddl_text_from_source(const nlohmann::json& source);
nlohmann::json pddl_text_to_source(const PddlText& text);

// inputs = {TASK.sas} or {DOMAIN, PROBLEM}. Throws UsageError for any other number of
// inputs, InputError (exit 31, file:line located) for bad files, UnsupportedError (34).
LoadedTask load_task_inputs(const std::vector<std::string>& inputs, const TranslateOptions& options,
                            ResourceLimits& limits);

}  // namespace mars::sas
