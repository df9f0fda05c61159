// Shared by the sas tests: translating a domain/problem pair, finding variables by their
// value names, and the Fast Downward reference figures.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "parser/parser.h"
#include "sas/task.h"
#include "sas/translate.h"

namespace mars::test {

inline sas::TranslationResult translate_files(const std::filesystem::path& domain,
                                              const std::filesystem::path& problem,
                                              const sas::TranslateOptions& options = {}) {
  pddl::ParsedTask parsed = pddl::load_task(domain.string(), problem.string());
  ResourceLimits limits;
  return sas::translate(parsed.domain, parsed.problem, options, limits);
}

// The variables whose values (ignoring "<none of those>" / NegatedAtom) all start with one
// of the prefixes, e.g. "Atom at(rover0, ".
inline std::vector<int> variables_with_values(const sas::Task& task,
                                              const std::vector<std::string>& prefixes) {
  std::vector<int> out;
  for (int v = 0; v < task.num_variables(); ++v) {
    bool all = true;
    int atoms = 0;
    for (const std::string& value : task.variables[v].values) {
      if (value.rfind("Atom ", 0) != 0) continue;
      ++atoms;
      bool match = false;
      for (const std::string& p : prefixes) match = match || value.rfind(p, 0) == 0;
      all = all && match;
    }
    if (all && atoms > 0) out.push_back(v);
  }
  return out;
}

struct ReferenceRow {
  double translate_time_s = 0;
  int sas_variables = 0;
  int sas_operators = 0;
};

// (domain, problem) -> FD's figures from reference/fd-lama-first.tsv beside the benchmarks.
std::optional<std::map<std::pair<std::string, std::string>, ReferenceRow>> reference_rows();

}  // namespace mars::test
