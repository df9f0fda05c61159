// load_task: the one call the later stages make to get a checked task.
#include <fmt/format.h>

#include "core/file_io.h"
#include "parser/checks.h"
#include "parser/parser.h"

namespace mars::pddl {

ParsedTask load_task(const std::string& domain_path, const std::string& problem_path) {
  return load_task_text(read_file(domain_path), domain_path, read_file(problem_path),
                        problem_path);
}

ParsedTask load_task_text(const std::string& domain_text, const std::string& domain_path,
                          const std::string& problem_text, const std::string& problem_path) {
  ParsedTask task{
      parse_domain(domain_text, domain_path), parse_problem(problem_text, problem_path), {}};
  task.warnings = check_domain(task.domain, domain_text);
  auto more = check_problem(task.domain, task.problem, problem_text);
  task.warnings.insert(task.warnings.end(), more.begin(), more.end());
  return task;
}

}  // namespace mars::pddl
