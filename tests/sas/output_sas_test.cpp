// output.sas: writing and reading back gives the same task, the text follows Fast
// Downward's layout, and malformed files give located errors (exit 31).
#include "sas/output_sas.h"

#include <fmt/format.h>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "sas/load.h"
#include "sas_helpers.h"
#include "tests/support/test_support.h"

using namespace mars;

namespace {

sas::Task small_task() {
  sas::Task task;
  task.use_metric = true;
  task.variables.push_back(
      {"var0",
       -1,
       {"Atom at(rover0, waypoint1)", "Atom at(rover0, waypoint2)", "<none of those>"}});
  task.variables.push_back({"var1", -1, {"Atom full(store0)", "NegatedAtom full(store0)"}});
  task.mutex_groups.push_back({{{0, 0}, {1, 0}}});
  task.initial_state = {0, 1};
  task.goal = {{0, 1}};
  sas::Operator nav{"navigate rover0 waypoint1 waypoint2", {{0, 0}}, {{{}, 0, 1}}, 3, {}, {}};
  sas::Operator fill{"fill store0", {{0, 1}}, {{{{0, 1}}, 1, 0}, {{}, 1, 0}}, 1, {}, {}};
  sas::Operator cond{"drop store0", {{1, 0}}, {{{{0, 0}}, 0, 2}, {{}, 1, 1}}, 0, {}, {}};
  task.operators = {nav, fill, cond};
  sas::validate(task);
  return task;
}

void require_same(const sas::Task& a, const sas::Task& b) {
  REQUIRE(a.use_metric == b.use_metric);
  REQUIRE(a.variables.size() == b.variables.size());
  for (std::size_t v = 0; v < a.variables.size(); ++v) {
    CHECK(a.variables[v].name == b.variables[v].name);
    CHECK(a.variables[v].values == b.variables[v].values);
  }
  CHECK(a.mutex_groups == b.mutex_groups);
  CHECK(a.initial_state == b.initial_state);
  CHECK(a.goal == b.goal);
  REQUIRE(a.operators.size() == b.operators.size());
  for (std::size_t o = 0; o < a.operators.size(); ++o) {
    // output.sas has no place for the static atoms an operator relied on.
    sas::Operator op = a.operators[o];
    op.static_true.clear();
    op.static_false.clear();
    CHECK(op == b.operators[o]);
  }
}

std::string error_of(const std::string& text) {
  try {
    sas::read_output_sas(text, "bad.sas");
  } catch (const InputError& e) {
    CHECK(e.code() == ExitCode::BadInput);
    return e.what();
  }
  FAIL("no error for malformed output.sas");
  return {};
}

}  // namespace

TEST_CASE("output.sas text follows Fast Downward's format to the letter", "[sas][output]") {
  const std::string text = sas::write_output_sas(small_task());
  const std::string expected =
      "begin_version\n3\nend_version\nbegin_metric\n1\nend_metric\n2\n"
      "begin_variable\nvar0\n-1\n3\nAtom at(rover0, waypoint1)\nAtom at(rover0, waypoint2)\n"
      "<none of those>\nend_variable\n"
      "begin_variable\nvar1\n-1\n2\nAtom full(store0)\nNegatedAtom full(store0)\nend_variable\n"
      "1\nbegin_mutex_group\n2\n0 0\n1 0\nend_mutex_group\n"
      "begin_state\n0\n1\nend_state\n"
      "begin_goal\n1\n0 1\nend_goal\n"
      "3\n"
      "begin_operator\nnavigate rover0 waypoint1 waypoint2\n0\n1\n0 0 0 1\n3\nend_operator\n"
      "begin_operator\nfill store0\n1\n0 1\n2\n1 0 1 1 -1 0\n0 1 -1 0\n1\nend_operator\n"
      "begin_operator\ndrop store0\n0\n2\n1 0 0 0 -1 2\n0 1 0 1\n0\nend_operator\n"
      "0\n";
  CHECK(text == expected);
}

TEST_CASE("output.sas write -> read gives the same task and the same text", "[sas][output]") {
  const sas::Task task = small_task();
  const std::string text = sas::write_output_sas(task);
  const sas::Task back = sas::read_output_sas(text, "small.sas");
  require_same(task, back);
  CHECK(sas::write_output_sas(back) == text);
}

TEST_CASE("output.sas round trip on translated benchmark tasks", "[sas][output][benchmarks]") {
  auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder absent: round trip on benchmarks skipped");
    return;
  }
  int checked = 0;
  for (const auto& inst : instances) {
    if (inst.problem_name != "p01" && inst.problem_name != "p03") continue;
    INFO(inst.domain_name << " " << inst.problem_name);
    const sas::Task task = test::translate_files(inst.domain, inst.problem).task;
    const std::string text = sas::write_output_sas(task);
    const sas::Task back = sas::read_output_sas(text, "t.sas");
    require_same(task, back);
    CHECK(sas::write_output_sas(back) == text);
    ++checked;
  }
  CHECK(checked >= 10);
}

TEST_CASE("malformed output.sas gives located errors", "[sas][output]") {
  const std::string good = sas::write_output_sas(small_task());
  auto replace_line = [&](int line_no, const std::string& with) {
    std::string out;
    int n = 1;
    std::size_t start = 0;
    while (start < good.size()) {
      std::size_t end = good.find('\n', start);
      std::string line = good.substr(start, end - start);
      out += (n == line_no ? with : line) + "\n";
      start = end + 1;
      ++n;
    }
    return out;
  };
  SECTION("wrong version") {
    CHECK_THAT(error_of(replace_line(2, "2")), Catch::Contains("bad.sas:2:"));
  }
  SECTION("not a number") {
    CHECK_THAT(error_of(replace_line(7, "two")), Catch::Contains("bad.sas:7:"));
  }
  SECTION("value out of range in the initial state") {
    const std::string e = error_of(replace_line(30, "5"));
    CHECK_THAT(e, Catch::Contains("bad.sas:30:"));
    CHECK_THAT(e, Catch::Contains("out of range"));
  }
  SECTION("unknown variable in an effect") {
    const std::string e = error_of(replace_line(42, "0 7 0 1"));
    CHECK_THAT(e, Catch::Contains("bad.sas:42:"));
    CHECK_THAT(e, Catch::Contains("variable 7"));
  }
  SECTION("truncated file") {
    const std::string e = error_of(good.substr(0, good.find("begin_goal")));
    CHECK_THAT(e, Catch::Contains("unexpected end of file"));
  }
  SECTION("missing section keyword") {
    CHECK_THAT(error_of(replace_line(1, "begin_versio")), Catch::Contains("bad.sas:1:"));
  }
  SECTION("trailing garbage") {
    CHECK_THAT(error_of(good + "junk\n"), Catch::Contains("bad.sas:"));
  }
  SECTION("effect line of the wrong length") {
    CHECK_THAT(error_of(replace_line(42, "0 0 0")), Catch::Contains("bad.sas:42:"));
  }
  SECTION("a carriage return inside a name (it could not be written back as read)") {
    const int name_line = 9;  // the first variable's name, after version, metric and count
    const std::string e = error_of(replace_line(name_line, "var0\r\r"));
    CHECK_THAT(e, Catch::Contains("bad.sas:9:"));
    CHECK_THAT(e, Catch::Contains("carriage return"));
    // One '\r' is a Windows line end, and is read.
    CHECK_NOTHROW(sas::read_output_sas(replace_line(name_line, "var0\r"), "crlf.sas"));
  }
}

TEST_CASE("load_task_inputs reads .sas and PDDL, and refuses other input counts", "[sas][load]") {
  test::TempDir dir;
  const auto path = dir / "task.sas";
  test::write_text(path, sas::write_output_sas(small_task()));
  ResourceLimits limits;
  sas::LoadedTask loaded = sas::load_task_inputs({path.string()}, {}, limits);
  CHECK(loaded.task.num_operators() == 3);
  CHECK(loaded.source["kind"] == "sas");
  CHECK_FALSE(loaded.proven_unsolvable);
  CHECK_THROWS_AS(sas::load_task_inputs({}, {}, limits), UsageError);
  CHECK_THROWS_AS(sas::load_task_inputs({"a", "b", "c"}, {}, limits), UsageError);
  test::write_text(dir / "bad.sas", "begin_version\n3\nend_version\nbegin_metric\nx\n");
  try {
    sas::load_task_inputs({(dir / "bad.sas").string()}, {}, limits);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("bad.sas:5:"));
  }
  const auto src = test::source_dir();
  if (std::filesystem::exists(src / "domains/mars/domain.pddl")) {
    sas::LoadedTask pddl = sas::load_task_inputs(
        {(src / "domains/mars/domain.pddl").string(), (src / "problems/mars/paper.pddl").string()},
        {}, limits);
    CHECK(pddl.source["kind"] == "pddl");
    CHECK(pddl.task.num_operators() > 0);
  }
}

TEST_CASE("a count larger than the rest of the file is refused before allocating for it",
          "[sas][output]") {
  // fuzz_sas's timeout (tests/fuzz, 2026-12-16): 90 bytes declaring 260 million variables
  // made the reader allocate them all first.
  const std::string found =
      "begin_version\n3\nend_version\nbegin_metric\n0\nend_metric\n00000000000260419706";
  const std::string e = error_of(found);
  CHECK_THAT(e, Catch::Contains("bad.sas:7:"));
  CHECK_THAT(e, Catch::Contains("the number of variables is 260419706, but only 0 bytes follow"));
  // The same for a domain size, a mutex group, the operators: every count is checked.
  const std::string good = sas::write_output_sas(small_task());
  const std::size_t at = good.find("begin_operator\n");
  REQUIRE(at != std::string::npos);
  const std::size_t count_start = good.rfind('\n', at - 2) + 1;  // the line before: the count
  std::string many_ops = good.substr(0, count_start) + "1000000\n" + good.substr(at);
  CHECK_THAT(error_of(many_ops), Catch::Contains("the number of operators is 1000000, but only"));
  // A count the file can hold is still read as before.
  CHECK_NOTHROW(sas::read_output_sas(good, "good.sas"));
}
