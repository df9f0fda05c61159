// Every file under tests/data/bad/ is one kind of mistake. Its first line says what mars
// must answer: `; expect CODE LINE:COL MESSAGE`, the second which good file it is paired
// with (`; problem FILE` when the bad file is a domain, `; domain FILE` when it is a
// problem). Files that cannot carry a comment (empty, binary) have it in FILE.expect.
#include "tests/parser/bad_files.h"

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "parser/parser.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;

TEST_CASE("bad files: at least 30, each with a readable expectation", "[parser][bad]") {
  const auto cases = test::bad_file_cases();
  CHECK(cases.size() >= 30);
  for (const auto& c : cases) {
    INFO(c.bad.string());
    CHECK((c.code == 31 || c.code == 34));
    CHECK(c.line > 0);
    CHECK(c.column > 0);
    CHECK_FALSE(c.message.empty());
    CHECK(fs::exists(c.domain));
    CHECK(fs::exists(c.problem));
  }
}

TEST_CASE("bad files: load_task fails at the expected line and column", "[parser][bad]") {
  for (const auto& c : test::bad_file_cases()) {
    DYNAMIC_SECTION(c.bad.filename().string()) {
      INFO("expect " << c.code << " " << c.line << ":" << c.column << " " << c.message);
      bool threw = false;
      try {
        pddl::load_task(c.domain.string(), c.problem.string());
      } catch (const InputError& e) {
        threw = true;
        INFO(e.what());
        CHECK(c.code == 31);
        CHECK(e.code() == ExitCode::BadInput);
        CHECK(e.where().file == c.bad.string());
        CHECK(e.where().line == c.line);
        CHECK(e.where().column == c.column);
        CHECK_THAT(e.message(), Catch::Contains(c.message));
        // The rendered diagnostic starts with the location and shows a caret.
        CHECK_THAT(
            std::string(e.what()),
            Catch::StartsWith(fmt::format("{}:{}:{}: error: ", c.bad.string(), c.line, c.column)));
      } catch (const UnsupportedError& e) {
        threw = true;
        INFO(e.what());
        CHECK(c.code == 34);
        CHECK_THAT(
            std::string(e.what()),
            Catch::StartsWith(fmt::format("{}:{}:{}: error: ", c.bad.string(), c.line, c.column)));
        CHECK_THAT(std::string(e.what()), Catch::Contains(c.message));
      }
      CHECK(threw);
    }
  }
}

TEST_CASE("200 000 nested lists are bad input, not a stack overflow", "[parser][bad]") {
  std::string deep = "(define (domain d) (:predicates (p)) (:action a :precondition ";
  const size_t first = deep.size();
  for (int i = 0; i < 200000; ++i) deep += "(and ";
  deep.append(200000, ')').append("))");
  try {
    pddl::parse_domain(deep, "deep.pddl");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where().line == 1);
    // '(' number 1001: define and action, then 998 of the deep ones are allowed.
    CHECK(e.where().column == static_cast<int>(first + 998 * 5) + 1);
    CHECK_THAT(e.message(), Catch::Contains("nested deeper than 1000"));
  }
  // Bare parentheses, with and without their closing ones: located bad input too.
  const std::string open(200000, '(');
  const std::string header = "(define (domain d) (:action a :precondition ";
  for (const std::string& bare :
       {open, std::string(open).append(200000, ')'), std::string(header).append(open)}) {
    try {
      pddl::parse_domain(bare, "bare.pddl");
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.where().line == 1);
      CHECK(e.where().column > 0);
    }
  }
  // Exactly the limit is fine.
  std::string ok = "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition ";
  for (int i = 0; i < pddl::kMaxNestingDepth - 2; ++i) ok += "(and ";
  ok.append(pddl::kMaxNestingDepth - 2, ')').append("))");
  CHECK_NOTHROW(pddl::parse_domain(ok, "ok.pddl"));
}
