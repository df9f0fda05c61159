#include "sas/load.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "sas/output_sas.h"

namespace mars::sas {

namespace {

// PDDL opens with '(' after blanks and ';' comments; output.sas opens with "begin_version".
bool looks_like_pddl(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == ';') {
      i = text.find('\n', i);
      if (i == std::string::npos) return false;
    } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      return c == '(';
    }
    ++i;
  }
  return false;
}

}  // namespace

LoadedTask load_task_inputs(const std::vector<std::string>& inputs, const TranslateOptions& options,
                            ResourceLimits& limits) {
  LoadedTask loaded;
  if (inputs.size() == 1) {
    const std::string& path = inputs[0];
    const std::string text = read_file(path);
    if (looks_like_pddl(text))
      throw UsageError(fmt::format(
          "'{}' is PDDL, not a SAS+ task: give the problem file too (DOMAIN PROBLEM), or a "
          "TASK.sas written by `mars translate`",
          path));
    loaded.task = read_output_sas(text, path);
    loaded.source = {{"kind", "sas"}, {"file", path}};
    return loaded;
  }
  if (inputs.size() != 2)
    throw UsageError(fmt::format(
        "expected a task as TASK.sas or as DOMAIN PROBLEM, got {} input files", inputs.size()));
  pddl::ParsedTask parsed = pddl::load_task(inputs[0], inputs[1]);
  pddl::report_warnings(parsed);
  loaded.warnings = std::move(parsed.warnings);
  TranslationResult result = translate(parsed.domain, parsed.problem, options, limits);
  loaded.task = std::move(result.task);
  loaded.proven_unsolvable = result.proven_unsolvable;
  loaded.figures = std::move(result.figures);
  loaded.source = {{"kind", "pddl"}, {"domain", inputs[0]}, {"problem", inputs[1]}};
  return loaded;
}

}  // namespace mars::sas
