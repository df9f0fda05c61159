// Semantic checks on a parsed domain and problem: everything a syntactically valid PDDL
// file can still get wrong (undefined or duplicate names, arities, types, unbound
// variables). Each error is an InputError at the offending token; lenient issues (a
// requirement used but not declared, a problem naming another domain) are warnings.
// Constructs Fast Downward reads though PDDL does not allow them (a type declared twice)
// are read as FD reads them and noted as leniencies (parser/leniencies.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "parser/ast.h"

namespace mars::pddl {

// `source_text` (the file's text, may be empty) only serves to show the offending line.
// Return the warnings as "file:line:col: message"; leniencies are appended to
// `leniencies` when given.
std::vector<std::string> check_domain(const Domain& domain, std::string_view source_text = {},
                                      std::vector<std::string>* leniencies = nullptr);
std::vector<std::string> check_problem(const Domain& domain, const Problem& problem,
                                       std::string_view source_text = {},
                                       std::vector<std::string>* leniencies = nullptr);

}  // namespace mars::pddl
