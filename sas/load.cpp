#include "sas/load.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "sas/output_sas.h"

namespace mars::sas {

LoadedTask load_task_inputs(const std::vector<std::string>& inputs,
                            const TranslateOptions& options, ResourceLimits& limits) {
  LoadedTask loaded;
  if (inputs.size() == 1) {
    const std::string& path = inputs[0];
    loaded.task = read_output_sas(read_file(path), path);
    loaded.source = {{"kind", "sas"}, {"file", path}};
    return loaded;
  }
  if (inputs.size() != 2)
    throw UsageError(fmt::format(
        "expected a task as TASK.sas or as DOMAIN PROBLEM, got {} input files", inputs.size()));
  pddl::ParsedTask parsed = pddl::load_task(inputs[0], inputs[1]);
  for (const std::string& w : parsed.warnings) warning("{}", w);
  loaded.warnings = std::move(parsed.warnings);
  TranslationResult result = translate(parsed.domain, parsed.problem, options, limits);
  loaded.task = std::move(result.task);
  loaded.proven_unsolvable = result.proven_unsolvable;
  loaded.figures = std::move(result.figures);
  loaded.source = {{"kind", "pddl"}, {"domain", inputs[0]}, {"problem", inputs[1]}};
  return loaded;
}

}  // namespace mars::sas
