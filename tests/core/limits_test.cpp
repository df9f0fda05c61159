#include "core/limits.h"

#include <catch2/catch.hpp>

#include "core/error.h"

using namespace mars;

TEST_CASE("durations accept plain seconds and s/m/h suffixes", "[core]") {
  CHECK(parse_duration_seconds("300") == 300.0);
  CHECK(parse_duration_seconds("300s") == 300.0);
  CHECK(parse_duration_seconds("5m") == 300.0);
  CHECK(parse_duration_seconds("1.5h") == 5400.0);
  CHECK_THROWS_AS(parse_duration_seconds("five"), UsageError);
  CHECK_THROWS_AS(parse_duration_seconds("5x"), UsageError);
  CHECK_THROWS_AS(parse_duration_seconds("-3"), UsageError);
}

TEST_CASE("memory sizes accept K/M/G and default to MiB", "[core]") {
  CHECK(parse_memory_bytes("8G") == 8ull << 30);
  CHECK(parse_memory_bytes("512M") == 512ull << 20);
  CHECK(parse_memory_bytes("512") == 512ull << 20);
  CHECK(parse_memory_bytes("64k") == 64ull << 10);
  CHECK_THROWS_AS(parse_memory_bytes("lots"), UsageError);
  CHECK_THROWS_AS(parse_memory_bytes("3T"), UsageError);
}

TEST_CASE("a zero time limit is hit at once, none is never hit", "[core]") {
  ResourceLimits zero(0.0, std::nullopt);
  CHECK(zero.check_now() == LimitHit::Time);
  ResourceLimits none;
  CHECK(none.check_now() == LimitHit::None);
  CHECK(current_rss_bytes() > 0);
}

TEST_CASE("diagnostics put a caret under the column", "[core]") {
  std::string text = render_diagnostic({"d.pddl", 3, 5}, "unexpected ')'", "(a (b)))");
  CHECK(text == "d.pddl:3:5: error: unexpected ')'\n  (a (b)))\n      ^");
}
