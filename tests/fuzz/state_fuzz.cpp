// libFuzzer target for the observed-state readers (reactive/observation/observed_state.h): the JSON
// form
// {"facts": [...]} and the PDDL (:init ...) form (first byte: even JSON, odd PDDL), then the
// atoms mapped onto the task of the paper's Mars example by reactive::ObservationReader (with
// the PDDL, so unknown atoms meet the vocabulary too). Only mars::Error may come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "parser/parser.h"
#include "reactive/observation/observation.h"
#include "reactive/observation/observed_state.h"
#include "sas/load.h"
#include "sas/translate.h"

namespace {

constexpr const char* kDomain = MARS_SOURCE_DIR "/domains/mars/domain.pddl";
constexpr const char* kProblem = MARS_SOURCE_DIR "/problems/mars/paper.pddl";

const mars::sas::Task& paper_task() {
  static const mars::sas::Task task = [] {
    const auto parsed = mars::pddl::load_task(kDomain, kProblem);
    mars::ResourceLimits limits;
    return mars::sas::translate(parsed.domain, parsed.problem, {}, limits).task;
  }();
  return task;
}

mars::sas::PddlText paper_pddl() {
  return {kDomain, kProblem, mars::read_file(kDomain), mars::read_file(kProblem)};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const mars::reactive::ObservationReader reader(paper_task(), paper_pddl());
  try {
    const auto atoms = data[0] & 1 ? mars::reactive::atoms_from_pddl(text, "state.pddl")
                                   : mars::reactive::atoms_from_state_json(
                                         mars::parse_json_text(text, "s.json"), "s.json");
    reader.read(atoms, "state");
  } catch (const mars::Error&) {
  }
  return 0;
}
