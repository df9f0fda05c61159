// The PDDL text a task was translated from, as plan.json and ts.json carry it, so that later
// stages can ground the problem again (from an observed state) without the files.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace mars::sas {

// The PDDL a task was translated from, as plan.json and ts.json carry it (empty when the
// task came from a .sas file).
struct PddlText {
  std::string domain_file, problem_file;  // paths, for messages
  std::string domain, problem;            // the texts
  bool present() const { return !domain.empty() && !problem.empty(); }
};
// From a LoadedTask::source (or plan.json "source"); empty when it holds no texts.
PddlText pddl_text_from_source(const nlohmann::json& source);
nlohmann::json pddl_text_to_source(const PddlText& text);

}  // namespace mars::sas
