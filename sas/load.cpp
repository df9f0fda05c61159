#include "sas/load.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "sas/output_sas.h"
#include "sas/temporal_translate.h"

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
  const std::string domain_text = read_file(inputs[0]);
  const std::string problem_text = read_file(inputs[1]);
  pddl::ParsedTask parsed = pddl::load_task_text(domain_text, inputs[0], problem_text, inputs[1]);
  pddl::report_warnings(parsed);
  loaded.warnings = std::move(parsed.warnings);
  if (is_temporal(parsed.domain)) {
    TemporalTranslation result =
        translate_temporal_task(parsed.domain, parsed.problem, options, limits);
    loaded.task = result.temporal.task;
    loaded.temporal = std::move(result.temporal);
    loaded.proven_unsolvable = result.proven_unsolvable;
    loaded.figures = std::move(result.figures);
  } else {
    TranslationResult result = translate(parsed.domain, parsed.problem, options, limits);
    loaded.task = std::move(result.task);
    loaded.proven_unsolvable = result.proven_unsolvable;
    loaded.figures = std::move(result.figures);
  }
  // The texts travel with the task, so that a later stage can ground again (from an
  // observed state the task cannot express) without the files.
  loaded.source = {{"kind", "pddl"},
                   {"domain", inputs[0]},
                   {"problem", inputs[1]},
                   {"domain_text", domain_text},
                   {"problem_text", problem_text}};
  return loaded;
}

PddlText pddl_text_from_source(const nlohmann::json& source) {
  PddlText out;
  if (!source.is_object()) return out;
  auto get = [&](const char* key, std::string& into) {
    auto it = source.find(key);
    if (it != source.end() && it->is_string()) into = it->get<std::string>();
  };
  get("domain", out.domain_file);
  get("problem", out.problem_file);
  get("domain_text", out.domain);
  get("problem_text", out.problem);
  return out;
}

nlohmann::json pddl_text_to_source(const PddlText& text) {
  if (!text.present()) return nlohmann::json::object();
  return {{"kind", "pddl"},
          {"domain", text.domain_file},
          {"problem", text.problem_file},
          {"domain_text", text.domain},
          {"problem_text", text.problem}};
}

}  // namespace mars::sas
