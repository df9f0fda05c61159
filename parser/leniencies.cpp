#include "parser/leniencies.h"

#include <fmt/format.h>

#include "parser/source.h"

namespace mars::pddl {

void Leniencies::note(std::string_view kind, Location at, std::string message) {
  for (Kind& k : kinds_) {
    if (k.kind == kind) {
      ++k.count;
      return;
    }
  }
  kinds_.push_back({std::string(kind), at, std::move(message), 1});
}

std::vector<std::string> Leniencies::render(const SourceFile& source) const {
  std::vector<std::string> out;
  for (const Kind& k : kinds_) {
    std::string message = k.message;
    if (k.count > 1) message += fmt::format(" ({} times in this file)", k.count);
    out.push_back(source.locate(k.first, message));
  }
  return out;
}

}  // namespace mars::pddl
