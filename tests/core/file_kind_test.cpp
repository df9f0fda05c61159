// What kind of mars file a JSON document is (core/file_kind.h), and the refusal that names
// both the kind expected and the kind given.
#include "core/file_kind.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_reader.h"

using namespace mars;
using Catch::Matchers::Contains;
using nlohmann::json;

TEST_CASE("json_file_kind knows the files mars writes and those users write", "[core][file-kind]") {
  CHECK_THAT(json_file_kind(json{{"format", "mars-plan"}, {"version", 1}}),
             Contains("a plan.json"));
  CHECK_THAT(json_file_kind(json{{"format", "mars-ts"}}), Contains("a T'"));
  CHECK_THAT(json_file_kind(json{{"format", "mars-failures"}}), Contains("a failure model"));
  CHECK(json_file_kind(json{{"facts", json::array()}}) == kObservedStateKind);
  CHECK(json_file_kind(json{{"events", json::array()}}) == kScenarioKind);
  CHECK_THAT(json_file_kind(json{{"status", "needs-help"}, {"help", json::array()}}),
             Contains("`mars repair`"));
  CHECK(json_file_kind(json{{"format", "other"}}).empty());
  CHECK(json_file_kind(json{{"events", 3}}).empty());
  CHECK(json_file_kind(json::array()).empty());
}

TEST_CASE("expect_file_format says what was expected and what was given", "[core][file-kind]") {
  const JsonReader in("f.json");
  auto error_of = [&](const json& d) {
    try {
      expect_file_format(in, d, "mars-plan", "a plan.json written by `mars plan`");
    } catch (const JsonKeyError& e) {
      CHECK(e.key() == "format");
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of(json{{"format", "mars-plan"}}).empty());
  const std::string expected =
      "key 'format': expected \"mars-plan\" (a plan.json written by `mars plan`); this is ";
  CHECK_THAT(error_of(json{{"facts", json::array()}}),
             Contains(expected + std::string(kObservedStateKind)));
  CHECK_THAT(error_of(json{{"version", 1}}), Contains(expected + "JSON without a \"format\" key"));
  CHECK_THAT(error_of(json{{"format", 7}}),
             Contains(expected + "JSON whose \"format\" is no string"));
  CHECK_THAT(error_of(json{{"format", "mars-x"}}),
             Contains(expected + "JSON of \"format\": \"mars-x\", no kind mars writes"));
  CHECK_THROWS_AS(expect_file_format(in, json::array(), "mars-plan", "a plan.json"), JsonKeyError);
  CHECK(other_kind_message(json{{"facts", json::array()}}, kObservedStateKind).empty());
  CHECK(other_kind_message(json{{"weird", 1}}, kObservedStateKind).empty());
  CHECK_THAT(other_kind_message(json{{"format", "mars-ts"}}, kObservedStateKind),
             Contains("expected an observed state ({\"facts\": [...]}); this is a T'"));
}
