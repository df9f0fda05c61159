// Text that is not UTF-8 is refused where it is read (core/utf8.h): a PDDL name with such a
// byte could be read, but never written back into plan.json (issue 24's exit 32).
#include "core/utf8.h"

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"
#include "parser/parser.h"

using namespace mars;
using Catch::Matchers::Contains;

TEST_CASE("UTF-8: well-formed sequences pass, the first ill-formed byte is found") {
  CHECK(invalid_utf8_at("") == std::string::npos);
  CHECK(invalid_utf8_at("(at rover-a w2) ; plain ASCII, longer than eight bytes") ==
        std::string::npos);
  CHECK(invalid_utf8_at("w\xC3\xA9 \xE6\x97\xA5 \xF0\x9F\x9A\x80 \xEF\xBB\xBF") ==
        std::string::npos);                             // é, 日, a rocket, a BOM
  CHECK(invalid_utf8_at("abcdefgh\xFF") == 8);          // after a whole ASCII word
  CHECK(invalid_utf8_at("w1\x80") == 2);                // a continuation byte alone
  CHECK(invalid_utf8_at("w1\xC3") == 2);                // a lead byte at the end
  CHECK(invalid_utf8_at("w1\xC3x") == 2);               // a lead byte without its continuation
  CHECK(invalid_utf8_at("\xC0\xAF") == 0);              // an overlong '/'
  CHECK(invalid_utf8_at("\xE0\x80\xAF") == 0);          // an overlong three-byte form
  CHECK(invalid_utf8_at("ok \xED\xA0\x80") == 3);       // a surrogate (U+D800)
  CHECK(invalid_utf8_at("\xF4\x90\x80\x80") == 0);      // past U+10FFFF
  CHECK(invalid_utf8_at("\xF8\x88\x80\x80\x80") == 0);  // five bytes: never UTF-8
}

TEST_CASE("UTF-8: the place of a bad byte, and a message that is text") {
  const auto bad = find_invalid_utf8("line one\n  (at rover\xFF-a w2)\n");
  REQUIRE(bad);
  CHECK(bad->line == 2);
  CHECK(bad->column == 12);
  CHECK(bad->line_text == "  (at rover?-a w2)");
  CHECK_THAT(bad->message, Contains("not UTF-8: byte 0xff"));
  CHECK(with_invalid_utf8_replaced("a\xE2\x82z\xC3\xA9") == "a??z\xC3\xA9");
  // An error's message is text even when it quotes the bad bytes.
  const UsageError quoted("'rover\xFF' is no agent");
  CHECK(invalid_utf8_at(quoted.what()) == std::string::npos);
  CHECK(std::string(quoted.what()) == "'rover?' is no agent");
}

TEST_CASE("PDDL with a byte that is not UTF-8 in a name is refused at its place") {
  const std::string domain =
      "(define (domain d) (:requirements :strips)\n"
      "  (:predicates (at\xFF ?x))\n"
      "  (:action go :parameters (?x) :precondition (at\xFF ?x) :effect (not (at\xFF ?x))))\n";
  try {
    pddl::parse_domain(domain, "bad-name.pddl");
    FAIL("a name with byte 0xff was accepted");
  } catch (const InputError& e) {
    CHECK(e.code() == ExitCode::BadInput);
    CHECK(e.where().file == "bad-name.pddl");
    CHECK(e.where().line == 2);
    CHECK(e.where().column == 19);
    CHECK_THAT(e.what(), Contains("bad-name.pddl:2:19: error: not UTF-8: byte 0xff"));
    CHECK(invalid_utf8_at(e.what()) == std::string::npos);  // the quoted line shows '?'
  }
}

TEST_CASE("PDDL with a byte that is not UTF-8 in a comment is refused too") {
  // The text goes into plan.json whole (domain_text), comments included.
  const std::string domain =
      "; caf\xE9 (Latin-1, not UTF-8)\n"
      "(define (domain d) (:requirements :strips) (:predicates (p)))\n";
  try {
    pddl::parse_domain(domain, "latin1.pddl");
    FAIL("a Latin-1 comment was accepted");
  } catch (const InputError& e) {
    CHECK(e.where().line == 1);
    CHECK(e.where().column == 6);
    CHECK_THAT(e.message(), Contains("byte 0xe9"));
  }
}

TEST_CASE("PDDL names in UTF-8 beyond ASCII are read") {
  const std::string domain =
      "(define (domain d) (:requirements :strips)\n"
      "  (:predicates (\xC3\xA0-w\xC3\xA9g ?x))\n"
      "  (:action go :parameters (?x) :precondition (\xC3\xA0-w\xC3\xA9g ?x) :effect (not "
      "(\xC3\xA0-w\xC3\xA9g ?x))))\n";
  const pddl::Domain d = pddl::parse_domain(domain, "utf8.pddl");
  REQUIRE(d.predicates.size() == 1);
  CHECK(d.predicates[0].name == "\xC3\xA0-w\xC3\xA9g");
}
