// Fast Downward's output.sas format, version 3: the file `mars translate` writes and every
// later command can read instead of PDDL. Written to the letter (section order, value
// names, prevail/pre_post operator lines), so Fast Downward's search reads our files too.
#pragma once

#include <string>

#include "sas/task.h"

namespace mars::sas {

// The whole task as output.sas text (0 axioms; `static_atoms` are not part of the format).
std::string write_output_sas(const Task& task);

// Parses output.sas text. `file` names the input in errors, which are mars::InputError
// (exit 31) located at "file:line". The result passes sas::validate; writing it again
// gives the same text. Axioms are refused (UnsupportedError): mars has no derived variables.
Task read_output_sas(const std::string& text, const std::string& file);

}  // namespace mars::sas
