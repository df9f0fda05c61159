// libFuzzer target for the plan readers: plan.json as `mars extend` and `mars repair` read it
// (planner/plan.h, with its SAS+ task) and as `mars validate` reads it (an IPC plan or a
// plan.json, validate/plan_reader.h), then validated as a temporal plan of the temporal Mars
// example (validate/temporal.h). Only mars::Error may come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_reader.h"
#include "parser/parser.h"
#include "planner/plan_file.h"
#include "validate/plan_reader.h"
#include "validate/temporal.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mars::read_json_text(text, "plan.json", [](const nlohmann::json& json) {
      return mars::planner::plan_from_json(json, "plan.json");
    });
  } catch (const mars::Error&) {
  }
  static const mars::pddl::ParsedTask temporal =
      mars::pddl::load_task(MARS_SOURCE_DIR "/domains/mars-temporal/domain.pddl",
                            MARS_SOURCE_DIR "/problems/mars-temporal/paper.pddl");
  try {
    const auto plan = mars::validate::parse_plan_text(text, "plan.txt");
    mars::validate::validate_temporal_plan(temporal.domain, temporal.problem, plan);
  } catch (const mars::Error&) {
  }
  return 0;
}
