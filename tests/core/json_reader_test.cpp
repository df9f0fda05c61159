// The JSON key-path reader: messages name the key, and read_json_text puts them at the
// key's line and column.
#include "core/json_reader.h"

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"

using namespace mars;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

std::string error_of(const std::string& text, const std::string& key_to_read) {
  try {
    read_json_text(text, "f.json", [&](const json& root) {
      const JsonReader in("f.json");
      const json& task = in.member(root, "task", "");
      const json& ops = in.array(in.member(task, "operators", "task"), "task.operators");
      for (std::size_t i = 0; i < ops.size(); ++i) {
        const std::string key = json_index("task.operators", i);
        if (key_to_read == "cost") in.integer(in.member(ops[i], "cost", key), key + ".cost");
        if (key_to_read == "name") in.string(in.member(ops[i], "name", key), key + ".name");
      }
      return 0;
    });
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("key paths", "[core][json]") {
  CHECK(json_key("", "task") == "task");
  CHECK(json_key("task", "goal") == "task.goal");
  CHECK(json_index("task.goal", 2) == "task.goal[2]");
}

TEST_CASE("an error at a key is put at its line and column", "[core][json]") {
  const std::string text =
      "{\"task\": {\n"
      "  \"operators\": [\n"
      "    {\"name\": \"a\", \"cost\": 1},\n"
      "    {\"name\": \"b \\\" ]}\", \"cost\": \"two\"}\n"
      "  ]}}\n";
  CHECK(error_of(text, "cost") ==
        "f.json:4:33: error: key 'task.operators[1].cost': expected an integer, found a string\n"
        "      {\"name\": \"b \\\" ]}\", \"cost\": \"two\"}\n" +
            std::string(2 + 32, ' ') + "^");
  CHECK(error_of(text, "name") == "(no error)");
}

TEST_CASE("a missing key is put at its parent", "[core][json]") {
  const std::string text = "{\"task\": {\"operators\": [{\"name\": \"a\"}]}}";
  CHECK_THAT(error_of(text, "cost"),
             Contains("f.json:1:25: error: key 'task.operators[0].cost': missing"));
  CHECK_THAT(error_of("{\"other\": 1}", "cost"),
             Contains("f.json:1:1: error: key 'task': missing"));
  CHECK_THAT(error_of("[1, 2]", "cost"), Contains("f.json:1:1: error: expected an object"));
}

TEST_CASE("a key in a long minified line is shown in a window", "[core][json]") {
  std::string text = "{\"task\": {\"operators\": [";
  for (int i = 0; i < 200; ++i) text += "{\"name\": \"op\", \"cost\": 1},";
  text += "{\"name\": \"op\", \"cost\": -1.5}]}}";
  const std::string error = error_of(text, "cost");
  CHECK_THAT(error, Contains("key 'task.operators[200].cost': expected an integer, found a number "
                             "that is not an integer"));
  CHECK_THAT(error, Contains(":1:5248: error:"));
  CHECK(error.size() < 500);
  CHECK_THAT(error, Contains("\"cost\": -1.5}]}}\n"));
}

TEST_CASE("malformed JSON is located too", "[core][json]") {
  CHECK_THAT(error_of("{\"task\": \n  [1,,]}", "cost"),
             Contains("f.json:2:6: error: not valid JSON"));
  CHECK_THAT(error_of("", "cost"), Contains("f.json:1:1: error: not valid JSON"));
}

TEST_CASE("integers out of range and wrong types are named", "[core][json]") {
  const JsonReader in("f.json");
  CHECK_THROWS_WITH(in.integer(json(1LL << 40), "n"),
                    "f.json: error: key 'n': integer 1099511627776 out of range");
  CHECK_THROWS_WITH(in.integer64(json(18446744073709551615ULL), "n"),
                    "f.json: error: key 'n': integer too large");
  CHECK_THROWS_WITH(in.boolean(json(nullptr), "b"),
                    "f.json: error: key 'b': expected true or false, found null");
  CHECK_THROWS_AS(in.member(json::array(), "x", "root"), JsonKeyError);
  CHECK(in.find(json::object(), "x", "") == nullptr);
  CHECK_THROWS_WITH(in.expect_string(json("x"), "format", "mars-plan", "(hint)"),
                    "f.json: error: key 'format': expected \"mars-plan\" (hint)");
}

TEST_CASE("a number too large for a double is bad input at its place", "[core][json]") {
  CHECK_THAT(error_of("{\"task\":\n  {\"operators\": 1e400}}", "cost"),
             Contains("f.json:2:17: error: number out of range: 1e400"));
}
