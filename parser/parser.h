// Reading PDDL: text -> AST (parser/ast.h), and load_task, which reads a domain and a
// problem file, parses both and runs every semantic check (parser/checks.h). Errors are
// thrown located at the offending token: InputError (exit 31) for bad PDDL,
// UnsupportedError (exit 34) for PDDL mars refuses on purpose (:derived, numeric fluents).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "parser/ast.h"

namespace mars::pddl {

// Deeper nesting than this is refused as bad input (keeps the recursive parser and
// everything downstream far from the stack limit).
inline constexpr int kMaxNestingDepth = 1000;

// Syntax only: `file` is used in messages. Names come out lower-cased.
Domain parse_domain(std::string_view text, const std::string& file);
Problem parse_problem(std::string_view text, const std::string& file);

struct ParsedTask {
  Domain domain;
  Problem problem;
  // "file:line:col: message" each, for the caller to print (report_warnings).
  std::vector<std::string> warnings;
  // Fast Downward's leniencies applied while reading (parser/leniencies.h), same form.
  std::vector<std::string> leniencies;
};
// Reads both files, parses, runs all semantic checks. Throws InputError (31) or
// UnsupportedError (34).
ParsedTask load_task(const std::string& domain_path, const std::string& problem_path);
// The same from texts already read (the paths name them in messages).
ParsedTask load_task_text(const std::string& domain_text, const std::string& domain_path,
                          const std::string& problem_text, const std::string& problem_path);

// Prints the warnings on stderr, and the leniencies too with -v (mars::Verbosity::Verbose).
void report_warnings(const ParsedTask& task);

}  // namespace mars::pddl
