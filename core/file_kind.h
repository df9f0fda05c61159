// What kind of mars file a JSON document is, so that a file of one kind given where another
// is expected is named for what it is (exit 31), not for the first key it lacks: the files
// mars writes say their kind in "format" (plan.json, ts.json, a failure model, ...), the
// ones users write are known by their keys (an observed state {"facts": ...}, a scenario
// {"events": ...}), and an answer of `mars repair` or `mars assist` by its "status".
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace mars {

class JsonReader;

// The kinds without a "format", as json_file_kind names them.
inline constexpr std::string_view kObservedStateKind = "an observed state ({\"facts\": [...]})";
inline constexpr std::string_view kScenarioKind = "a scenario ({\"events\": [...]})";

// "a plan.json (\"format\": \"mars-plan\", from `mars plan`)", kObservedStateKind, ..., or
// "" when it is of no kind mars knows.
std::string json_file_kind(const nlohmann::json& document);

// `document` must be an object whose "format" is `format`; else fails at key "format":
// expected "mars-plan" (`expected`: "a plan.json written by `mars plan`"); this is <kind>.
void expect_file_format(const JsonReader& in, const nlohmann::json& document,
                        std::string_view format, std::string_view expected);

// For the kinds without a "format": "expected <kind>; this is <its kind>" when `document`
// is a file of another kind mars knows, else "".
std::string other_kind_message(const nlohmann::json& document, std::string_view kind);
// The same as a failure at the root of `in`'s file.
void expect_no_other_kind(const JsonReader& in, const nlohmann::json& document,
                          std::string_view kind);

}  // namespace mars
