#include "core/limits.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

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

TEST_CASE("a thread CPU budget counts the thread's CPU time, not time spent waiting", "[core]") {
  ResourceLimits limits;
  CHECK_FALSE(limits.thread_cpu_left());
  limits.limit_thread_cpu(0.05);
  // A wall-clock budget of 0.05 s would be gone after this sleep; the CPU budget is not.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  CHECK(limits.check_now() == LimitHit::None);
  REQUIRE(limits.thread_cpu_left());
  CHECK(*limits.thread_cpu_left() > 0.02);
  // Work uses it up.
  volatile double sum = 0;
  while (limits.check_now() == LimitHit::None) sum = sum + 1;
  CHECK(limits.thread_cpu_used() >= 0.05);
  CHECK(*limits.thread_cpu_left() == 0.0);
  CHECK(limits.check() == LimitHit::Time);  // and stays hit
}

TEST_CASE("diagnostics put a caret under the column", "[core]") {
  std::string text = render_diagnostic({"d.pddl", 3, 5}, "unexpected ')'", "(a (b)))");
  CHECK(text == "d.pddl:3:5: error: unexpected ')'\n  (a (b)))\n      ^");
}
