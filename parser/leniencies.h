// Constructs outside the PDDL grammar that Fast Downward's translator reads anyway, and
// PDDL in the wild relies on (IPC zenotravel writes `(aircraft?a)`, IPC storage declares a
// type twice). mars reads them as FD does and says so: each kind once per file, at its
// first place, with how often it occurs. `mars check -v` (and -v on any command) prints
// them as warnings.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "parser/ast.h"

namespace mars::pddl {

class SourceFile;

class Leniencies {
 public:
  // `kind` groups the notes ("split-name"); `message` is the first one's text.
  void note(std::string_view kind, Location at, std::string message);
  // "file:line:col: message" each, "(N times in this file)" appended when N > 1.
  std::vector<std::string> render(const SourceFile& source) const;

 private:
  struct Kind {
    std::string kind;
    Location first;
    std::string message;
    int count = 0;
  };
  std::vector<Kind> kinds_;
};

}  // namespace mars::pddl
