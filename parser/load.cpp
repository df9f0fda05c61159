// load_task: the one call the later stages make to get a checked task.
#include <fmt/format.h>

#include "core/file_io.h"
#include "core/progress.h"
#include "parser/checks.h"
#include "parser/parser.h"

namespace mars::pddl {

ParsedTask load_task(const std::string& domain_path, const std::string& problem_path) {
  return load_task_text(read_file(domain_path), domain_path, read_file(problem_path), problem_path);
}

ParsedTask load_task_text(const std::string& domain_text, const std::string& domain_path,
                          const std::string& problem_text, const std::string& problem_path) {
  ParsedTask task{
      parse_domain(domain_text, domain_path), parse_problem(problem_text, problem_path), {}, {}};
  std::vector<std::string>& leniencies = task.leniencies;
  leniencies = task.domain.leniencies;
  task.warnings = check_domain(task.domain, domain_text, &leniencies);
  leniencies.insert(leniencies.end(), task.problem.leniencies.begin(),
                    task.problem.leniencies.end());
  auto more = check_problem(task.domain, task.problem, problem_text, &leniencies);
  task.warnings.insert(task.warnings.end(), more.begin(), more.end());
  return task;
}

void report_warnings(const ParsedTask& task) {
  for (const std::string& w : task.warnings) warning("{}", w);
  if (verbosity() == Verbosity::Verbose)
    for (const std::string& l : task.leniencies) warning("{}", l);
}

}  // namespace mars::pddl
