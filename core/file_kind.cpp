#include "core/file_kind.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/json_reader.h"

namespace mars {

namespace {

// The kinds mars writes, by their "format".
const char* kind_of_format(const std::string& format) {
  if (format == "mars-plan") return "a plan.json (\"format\": \"mars-plan\", from `mars plan`)";
  if (format == "mars-ts") return "a T' (\"format\": \"mars-ts\", from `mars extend`)";
  if (format == "mars-failures") return "a failure model (\"format\": \"mars-failures\")";
  if (format == "mars-check") return "the summary of `mars check --json`";
  if (format == "mars-run-check") return "the answer of `mars validate --events`";
  return nullptr;
}

}  // namespace

std::string json_file_kind(const nlohmann::json& d) {
  if (!d.is_object()) return {};
  if (const auto f = d.find("format"); f != d.end() && f->is_string())
    if (const char* kind = kind_of_format(f->get<std::string>())) return kind;
  if (d.contains("facts")) return std::string(kObservedStateKind);
  if (d.contains("events") && d["events"].is_array()) return std::string(kScenarioKind);
  if (d.contains("status") && d.contains("helpers")) return "an answer of `mars assist`";
  if (d.contains("status") && (d.contains("recovery") || d.contains("help")))
    return "an answer of `mars repair`";
  if (d.contains("status") && d.contains("failure_list"))
    return "the summary of `mars simulate` or `mars run`";
  return {};
}

void expect_file_format(const JsonReader& in, const nlohmann::json& d, std::string_view format,
                        std::string_view expected) {
  in.object(d, "");
  const auto f = d.find("format");
  if (f != d.end() && f->is_string() && f->get<std::string>() == format) return;
  std::string found = json_file_kind(d);
  if (found.empty() && f == d.end())
    found = "JSON without a \"format\" key";
  else if (found.empty() && f->is_string())
    found = fmt::format("JSON of \"format\": \"{}\", no kind mars writes", f->get<std::string>());
  else if (found.empty())
    found = "JSON whose \"format\" is no string";
  in.fail("format", fmt::format("expected \"{}\" ({}); this is {}", format, expected, found));
}

std::string other_kind_message(const nlohmann::json& d, std::string_view kind) {
  const std::string found = json_file_kind(d);
  if (found.empty() || found == kind) return {};
  return fmt::format("expected {}; this is {}", kind, found);
}

void expect_no_other_kind(const JsonReader& in, const nlohmann::json& d, std::string_view kind) {
  if (std::string message = other_kind_message(d, kind); !message.empty()) in.fail("", message);
}

}  // namespace mars
