// The temporal translation (sas/temporal_translate.h): durative actions as start and end
// snap operators with their over-all conditions and durations, on the shipped temporal Mars
// domain, small tasks that show each rule, and the IPC temporal benchmarks; `mars translate`
// writing it as JSON; and classical tasks translating byte for byte as before.
#include "sas/temporal_translate.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "sas/load.h"
#include "sas/output_sas.h"
#include "sas/task_json.h"
#include "sas/temporal_task_json.h"
#include "sas_helpers.h"
#include "tests/support/test_support.h"

using namespace mars;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

sas::TemporalTranslation translate_text(const std::string& domain, const std::string& problem) {
  pddl::ParsedTask parsed = pddl::load_task_text(domain, "d.pddl", problem, "p.pddl");
  ResourceLimits limits;
  return sas::translate_temporal_task(parsed.domain, parsed.problem, {}, limits);
}

sas::TemporalTask translate_pair(const fs::path& domain, const fs::path& problem) {
  pddl::ParsedTask parsed = pddl::load_task(domain.string(), problem.string());
  ResourceLimits limits;
  return sas::translate_temporal(parsed.domain, parsed.problem, {}, limits);
}

const sas::DurativeAction* find_action(const sas::TemporalTask& t, const std::string& name) {
  for (const sas::DurativeAction& a : t.actions)
    if (a.name == name) return &a;
  return nullptr;
}

// The variable and value of the atom "Atom p(a, b)", or {-1, -1}.
sas::Fact fact_of(const sas::Task& task, const std::string& value_name) {
  for (int v = 0; v < task.num_variables(); ++v) {
    const auto& values = task.variables[v].values;
    const auto it = std::find(values.begin(), values.end(), value_name);
    if (it != values.end()) return {v, static_cast<int>(it - values.begin())};
  }
  return {-1, -1};
}

bool sets(const sas::Operator& op, sas::Fact f) {
  return std::any_of(op.effects.begin(), op.effects.end(),
                     [&](const sas::Effect& e) { return e.var == f.var && e.value == f.value; });
}

bool requires_fact(const std::vector<sas::Fact>& facts, sas::Fact f) {
  return std::find(facts.begin(), facts.end(), f) != facts.end();
}

}  // namespace

TEST_CASE("classical tasks translate byte for byte as before the temporal translation",
          "[sas][translate]") {
  // tests/data/sas-golden/*.sas were written by mars at 0675329, before durative actions
  // were read; a classical task must give the same output.sas to the byte.
  const fs::path src = test::source_dir();
  const fs::path golden = src / "tests/data/sas-golden";
  const std::vector<std::tuple<std::string, fs::path, fs::path>> cases = {
      {"mars-paper.sas", src / "domains/mars/domain.pddl", src / "problems/mars/paper.pddl"},
      {"mars-team.sas", src / "domains/mars/domain.pddl", src / "problems/mars/team.pddl"},
      {"mars-p01.sas", src / "domains/mars/domain.pddl", src / "problems/mars/p01.pddl"},
      {"mars-p02.sas", src / "domains/mars/domain.pddl", src / "problems/mars/p02.pddl"},
      {"good.sas", src / "tests/data/good/domain.pddl", src / "tests/data/good/problem.pddl"},
      {"lenient.sas", src / "tests/data/lenient/domain.pddl",
       src / "tests/data/lenient/problem.pddl"}};
  for (const auto& [name, domain, problem] : cases) {
    INFO(name);
    const std::string expected = test::read_text(golden / name);
    REQUIRE_FALSE(expected.empty());
    CHECK(sas::write_output_sas(test::translate_files(domain, problem).task) == expected);
    // load_task_inputs, which every command uses, goes the classical way for them.
    ResourceLimits limits;
    const sas::LoadedTask loaded =
        sas::load_task_inputs({domain.string(), problem.string()}, {}, limits);
    CHECK_FALSE(loaded.temporal.has_value());
    CHECK(sas::write_output_sas(loaded.task) == expected);
  }
}

TEST_CASE("the temporal Mars domain: snap operators, durations, over-all conditions",
          "[sas][temporal][shipped]") {
  const fs::path src = test::source_dir();
  const sas::TemporalTask t = translate_pair(src / "domains/mars-temporal/domain.pddl",
                                             src / "problems/mars-temporal/paper.pddl");
  CHECK_NOTHROW(sas::validate_temporal(t));
  CHECK(t.minimize_makespan);
  CHECK_FALSE(t.task.use_metric);
  const sas::Task& task = t.task;
  // The rover's position is one variable: navigate takes it away at start, gives it at end.
  const sas::Fact at_w2 = fact_of(task, "Atom at(rover-a, w2)");
  const sas::Fact at_w1 = fact_of(task, "Atom at(rover-a, w1)");
  REQUIRE(at_w2.var >= 0);
  REQUIRE(at_w1.var == at_w2.var);
  const sas::Fact nowhere{at_w1.var, task.variables[at_w1.var].domain_size() - 1};
  CHECK(task.variables[at_w1.var].values.back() == "<none of those>");

  const sas::DurativeAction* drive = find_action(t, "navigate rover-a w2 w1");
  REQUIRE(drive);
  const sas::Operator& start = task.operators[drive->start_operator];
  const sas::Operator& end = task.operators[drive->end_operator];
  CHECK(start.name == "navigate rover-a w2 w1 [start]");
  CHECK(end.name == "navigate rover-a w2 w1 [end]");
  CHECK(requires_fact(start.preconditions, at_w2));
  CHECK(requires_fact(start.preconditions, fact_of(task, "Atom available(rover-a)")));
  CHECK(sets(start, nowhere));
  CHECK(sets(end, at_w1));
  CHECK(sets(end, fact_of(task, "Atom available(rover-a)")));
  // (/ (distance w2 w1) (speed rover-a)) = 10 / 2; the path must stay open while it drives.
  CHECK(drive->min_duration == 5.0);
  CHECK(drive->max_duration == 5.0);
  CHECK(drive->over_all == std::vector<sas::Fact>{fact_of(task, "Atom path(w2, w1)")});

  const sas::DurativeAction* sample = find_action(t, "sample-rock rover-a rover-a-store w1");
  REQUIRE(sample);
  CHECK(sample->min_duration == 8.0);
  CHECK(sample->over_all == std::vector<sas::Fact>{at_w1});
  // (* 2 (transmit-time lander-l)); over all: the rover and the lander stay (visibility is
  // static and compiled away).
  const sas::DurativeAction* send =
      find_action(t, "communicate-rock-data rover-a lander-l w1 w1 w2");
  REQUIRE(send);
  CHECK(send->min_duration == 3.0);
  CHECK(send->over_all.size() == 2);
  CHECK(requires_fact(send->over_all, at_w1));
  CHECK(requires_fact(send->over_all, fact_of(task, "Atom at-lander(lander-l, w2)")));
  CHECK(sets(task.operators[send->end_operator], fact_of(task, "Atom communicated-rock-data(w1)")));
  // No path between w2 and w2: no such drive.
  CHECK(find_action(t, "navigate rover-a w2 w2") == nullptr);
  // Every operator is the snap of exactly one durative action here.
  CHECK(task.num_operators() == 2 * static_cast<int>(t.actions.size()));
}

TEST_CASE("load_task_inputs gives the temporal task when the domain has durative actions",
          "[sas][temporal][load]") {
  const fs::path src = test::source_dir();
  ResourceLimits limits;
  const sas::LoadedTask loaded =
      sas::load_task_inputs({(src / "domains/mars-temporal/domain.pddl").string(),
                             (src / "problems/mars-temporal/paper.pddl").string()},
                            {}, limits);
  REQUIRE(loaded.temporal.has_value());
  CHECK(sas::task_to_json(loaded.task) == sas::task_to_json(loaded.temporal->task));
  CHECK_FALSE(loaded.proven_unsolvable);
  CHECK(loaded.source["kind"] == "pddl");
}

TEST_CASE("the classical translate refuses durative actions, at the first one", "[sas][temporal]") {
  pddl::ParsedTask parsed = pddl::load_task_text(
      "(define (domain d) (:requirements :durative-actions) (:predicates (p))\n"
      "  (:durative-action go :parameters () :duration (= ?duration 1)\n"
      "    :condition () :effect (at end (p))))\n",
      "d.pddl", "(define (problem x) (:domain d) (:init) (:goal (p)))\n", "p.pddl");
  ResourceLimits limits;
  try {
    sas::translate(parsed.domain, parsed.problem, {}, limits);
    FAIL("no error");
  } catch (const UnsupportedError& e) {
    CHECK(e.code() == ExitCode::Unsupported);
    CHECK_THAT(std::string(e.what()), Contains("d.pddl:2:4: error: durative action 'go'"));
  }
}

TEST_CASE("a duration that is negative or has no value is an error at the duration",
          "[sas][temporal]") {
  const std::string domain =
      "(define (domain d) (:requirements :typing :durative-actions :numeric-fluents)\n"
      "  (:types r) (:predicates (p ?x - r))\n"
      "  (:functions (len ?x - r))\n"
      "  (:durative-action go :parameters (?x - r)\n"
      "    :duration (= ?duration (- (len ?x) 1))\n"
      "    :condition () :effect (at end (p ?x))))\n";
  auto error_of = [&](const std::string& init) {
    try {
      translate_text(domain, "(define (problem x) (:domain d) (:objects a - r) (:init " + init +
                                 ") (:goal (p a)))\n");
    } catch (const InputError& e) {
      CHECK(e.where().file == "d.pddl");
      return e;
    }
    FAIL("no error");
    throw std::logic_error("unreachable");
  };
  const InputError undefined = error_of("");
  CHECK(undefined.where().line == 5);
  CHECK(undefined.where().column == 31);  // (len ?x)
  CHECK_THAT(undefined.message(), Contains("the duration of (go a) uses (len a), which has no "
                                           "value in the problem's :init"));
  const InputError negative = error_of("(= (len a) 0.5)");
  CHECK(negative.where().line == 5);
  CHECK(negative.where().column == 28);  // (- (len ?x) 1)
  CHECK_THAT(negative.message(), Contains("the duration of (go a) is -0.5"));
  CHECK(translate_text(domain,
                       "(define (problem x) (:domain d) (:objects a - r)\n"
                       "  (:init (= (len a) 3)) (:goal (p a)))\n")
            .temporal.actions.at(0)
            .min_duration == 2.0);
}

TEST_CASE(
    "a variable read only by an over-all condition stays, a value only a start reaches "
    "is reachable",
    "[sas][temporal]") {
  // As in matchcellar: `lit` is only made true by the start of `light` and only read by
  // the over-all condition of `mend`; a classical relevance analysis would drop it.
  const auto r = translate_text(
      "(define (domain d) (:requirements :durative-actions)\n"
      "  (:predicates (unused) (lit) (mended) (noted))\n"
      "  (:durative-action light :parameters () :duration (= ?duration 5)\n"
      "    :condition (at start (unused))\n"
      "    :effect (and (at start (not (unused))) (at start (lit)) (at end (not (lit)))))\n"
      "  (:durative-action mend :parameters () :duration (= ?duration 2)\n"
      "    :condition (over all (lit)) :effect (at end (mended)))\n"
      "  (:action note :parameters () :precondition (mended) :effect (noted)))\n",
      "(define (problem x) (:domain d) (:init (unused)) (:goal (noted)))\n");
  const sas::TemporalTask& t = r.temporal;
  CHECK_FALSE(r.proven_unsolvable);
  const sas::Fact lit = fact_of(t.task, "Atom lit()");
  REQUIRE(lit.var >= 0);
  const sas::DurativeAction* mend = find_action(t, "mend");
  const sas::DurativeAction* light = find_action(t, "light");
  REQUIRE(mend);
  REQUIRE(light);
  CHECK(mend->over_all == std::vector<sas::Fact>{lit});
  CHECK(sets(t.task.operators[light->start_operator], lit));
  // The instantaneous action is an operator no durative action names, without a suffix.
  int instantaneous = 0;
  for (int o = 0; o < t.task.num_operators(); ++o) {
    if (t.task.operators[o].name != "note ") continue;
    ++instantaneous;
    for (const sas::DurativeAction& a : t.actions)
      CHECK((a.start_operator != o && a.end_operator != o));
  }
  CHECK(instantaneous == 1);
}

TEST_CASE("a snap that changes nothing is kept with its partner", "[sas][temporal]") {
  // All of `hold`'s effects are at its start: its end changes nothing but must stay (the
  // action ends); `idle` changes nothing at all and goes.
  const auto r = translate_text(
      "(define (domain d) (:requirements :durative-actions :conditional-effects)\n"
      "  (:predicates (a) (b) (c))\n"
      "  (:durative-action hold :parameters () :duration (= ?duration 3)\n"
      "    :condition (at start (a)) :effect (at start (b)))\n"
      "  (:durative-action idle :parameters () :duration (= ?duration 1)\n"
      "    :condition (at start (a)) :effect ())\n"
      "  (:durative-action finish :parameters () :duration (= ?duration 1)\n"
      "    :condition (at start (b)) :effect (when (at end (b)) (at end (c)))))\n",
      "(define (problem x) (:domain d) (:init (a)) (:goal (c)))\n");
  const sas::TemporalTask& t = r.temporal;
  const sas::DurativeAction* hold = find_action(t, "hold");
  REQUIRE(hold);
  CHECK(t.task.operators[hold->end_operator].effects.empty());
  CHECK(find_action(t, "idle") == nullptr);
  const sas::DurativeAction* finish = find_action(t, "finish");
  REQUIRE(finish);
  // `when` at end: a conditional effect of the end operator (b was true at start already, so
  // the condition is kept only where it is not implied).
  CHECK(sets(t.task.operators[finish->end_operator], fact_of(t.task, "Atom c()")));
  CHECK(t.task.num_operators() == 4);
}

TEST_CASE("a temporal goal that is not relaxed-reachable gives the trivially unsolvable task",
          "[sas][temporal]") {
  // `b` is only reached by an end whose over-all condition nothing makes true.
  const auto r = translate_text(
      "(define (domain d) (:requirements :durative-actions) (:predicates (a) (b) (never))\n"
      "  (:durative-action go :parameters () :duration (= ?duration 1)\n"
      "    :condition (and (at start (a)) (over all (never))) :effect (at end (b))))\n",
      "(define (problem x) (:domain d) (:init (a)) (:goal (b)))\n");
  CHECK(r.proven_unsolvable);
  CHECK(r.unsolvable_reason == "no relaxed solution");
  CHECK(r.temporal.actions.empty());
  CHECK_NOTHROW(sas::validate_temporal(r.temporal));
  // A goal true at the start: the trivially solved task, no action needed.
  const auto done = translate_text(
      "(define (domain d) (:requirements :durative-actions) (:predicates (a) (b))\n"
      "  (:durative-action go :parameters () :duration (= ?duration 1)\n"
      "    :condition (at start (a)) :effect (at end (b))))\n",
      "(define (problem x) (:domain d) (:init (a) (b)) (:goal (b)))\n");
  CHECK_FALSE(done.proven_unsolvable);
  CHECK(done.temporal.actions.empty());
  CHECK(done.temporal.task.goal.size() == 1);
}

TEST_CASE("mars translate writes a temporal task as JSON and refuses output.sas",
          "[sas][temporal][cli]") {
  const fs::path src = test::source_dir();
  const std::string domain = (src / "domains/mars-temporal/domain.pddl").string();
  const std::string problem = (src / "problems/mars-temporal/paper.pddl").string();
  test::TempDir dir;
  const auto file =
      test::run_mars({"translate", domain, problem, "-o", (dir / "task.json").string()});
  REQUIRE(file.exit_code == 0);
  CHECK(file.out.empty());
  CHECK_THAT(file.err, Contains("durative actions"));
  const nlohmann::json json = nlohmann::json::parse(test::read_text(dir / "task.json"));
  CHECK(json["format"] == "mars-task");
  CHECK(json["version"] == 1);
  const sas::TemporalTask read =
      sas::temporal_from_json(json["task"], json["temporal_task"], "task.json");
  const sas::TemporalTask direct = translate_pair(domain, problem);
  CHECK(sas::task_to_json(read.task) == sas::task_to_json(direct.task));
  REQUIRE(read.actions.size() == direct.actions.size());
  for (std::size_t i = 0; i < read.actions.size(); ++i) {
    CHECK(read.actions[i].name == direct.actions[i].name);
    CHECK(read.actions[i].start_operator == direct.actions[i].start_operator);
    CHECK(read.actions[i].over_all == direct.actions[i].over_all);
    CHECK(read.actions[i].min_duration == direct.actions[i].min_duration);
  }
  const auto stdout_json = test::run_mars({"translate", domain, problem, "--format", "json"});
  CHECK(stdout_json.exit_code == 0);
  CHECK(nlohmann::json::parse(stdout_json.out) == json);
  // output.sas is classical: asked for, it is refused (34) and nothing is written.
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{}, {"-o", (dir / "task.sas").string()}, {"--format", "sas"}}) {
    std::vector<std::string> args{"translate", domain, problem};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto refused = test::run_mars(args);
    CHECK(refused.exit_code == 34);
    CHECK(refused.out.empty());
    CHECK_THAT(refused.err, Contains("output.sas is classical"));
  }
  CHECK_FALSE(fs::exists(dir / "task.sas"));
  // A classical task as JSON: the task alone.
  const auto classical = test::run_mars({"translate", (src / "domains/mars/domain.pddl").string(),
                                         (src / "problems/mars/paper.pddl").string(), "-o",
                                         (dir / "classical.json").string()});
  REQUIRE(classical.exit_code == 0);
  const nlohmann::json cj = nlohmann::json::parse(test::read_text(dir / "classical.json"));
  CHECK_FALSE(cj.contains("temporal_task"));
  CHECK(sas::write_output_sas(sas::task_from_json(cj["task"], "classical.json")) ==
        test::read_text(src / "tests/data/sas-golden/mars-paper.sas"));
}

TEST_CASE("a temporal task's JSON that does not fit is refused at its key", "[sas][temporal]") {
  const fs::path src = test::source_dir();
  const sas::TemporalTask t = translate_pair(src / "domains/mars-temporal/domain.pddl",
                                             src / "problems/mars-temporal/paper.pddl");
  const nlohmann::json task = sas::task_to_json(t.task);
  auto error_of = [&](const std::function<void(nlohmann::json&)>& spoil) {
    nlohmann::json temporal = sas::temporal_to_json(t);
    spoil(temporal);
    try {
      sas::temporal_from_json(task, temporal, "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of([](auto& j) { j["durative_actions"][0]["start"] = 9999; }),
             Contains("temporal_task.durative_actions[0].start"));
  CHECK_THAT(error_of([](auto& j) {
               j["durative_actions"][0]["end"] = j["durative_actions"][0]["start"];
             }),
             Contains("not '"));
  CHECK_THAT(error_of([](auto& j) { j["durative_actions"][1]["min_duration"] = -1; }),
             Contains("temporal_task.durative_actions[1].min_duration"));
  CHECK_THAT(error_of([](auto& j) {
               j["durative_actions"][0]["over_all"] = {{0, 99}};
             }),
             Contains("over_all[0]"));
  CHECK_THAT(error_of([](auto& j) { j.erase("minimize_makespan"); }),
             Contains("minimize_makespan"));
  CHECK(error_of([](auto&) {}) == "no error");
}

TEST_CASE("every temporal benchmark translates, with the variables one expects",
          "[sas][temporal][benchmarks]") {
  const auto instances = test::temporal_benchmark_instances();
  if (instances.empty()) {
    WARN("benchmarks-temporal not found beside the benchmark folder: skipped");
    return;
  }
  int translated = 0;
  for (const auto& inst : instances) {
    INFO(inst.domain_name << " " << inst.problem_name);
    const sas::TemporalTask t = translate_pair(inst.domain, inst.problem);
    CHECK_NOTHROW(sas::validate_temporal(t));
    CHECK_FALSE(t.actions.empty());
    CHECK(t.minimize_makespan);
    for (const sas::DurativeAction& a : t.actions) CHECK(a.min_duration > 0);
    ++translated;
    if (inst.problem_name != "p01") continue;
    const sas::Task& task = t.task;
    if (inst.domain_name == "rovers") {
      const auto vars = test::variables_with_values(task, {"Atom at(rover0, "});
      REQUIRE(vars.size() == 1);
      CHECK(task.variables[vars[0]].domain_size() >= 4);
    } else if (inst.domain_name == "sokoban") {
      CHECK(test::variables_with_values(task, {"Atom at(player-01, "}).size() == 1);
    } else if (inst.domain_name == "matchcellar") {
      // A match is unused, burning or spent: light(m) and unused(m) share a variable, and
      // mending a fuse needs the match burning over all.
      const sas::Fact light = fact_of(task, "Atom light(match0)");
      REQUIRE(light.var >= 0);
      CHECK(fact_of(task, "Atom unused(match0)").var == light.var);
      const sas::DurativeAction* mend = find_action(t, "mend_fuse fuse0 match0");
      REQUIRE(mend);
      CHECK(requires_fact(mend->over_all, light));
    } else if (inst.domain_name == "tms") {
      const sas::Fact ready = fact_of(task, "Atom ready(kiln0)");
      REQUIRE(ready.var >= 0);
      const sas::DurativeAction* bake = find_action(t, "bake-ceramic1 pone0 kiln0");
      REQUIRE(bake);
      CHECK(bake->over_all == std::vector<sas::Fact>{ready});
      CHECK(bake->min_duration == 15.0);
    } else if (inst.domain_name == "elevators") {
      // Durations from the problem's static functions: each slow move up takes the problem's
      // (travel-slow f1 f2).
      std::ifstream in(inst.problem);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      int moves = 0;
      for (const sas::DurativeAction& a : t.actions) {
        if (a.name.rfind("move-up-slow ", 0) != 0) continue;
        std::istringstream words(a.name);
        std::string name, lift, from, to;
        words >> name >> lift >> from >> to;
        const std::string value = "(= (travel-slow " + from + " " + to + ") ";
        const auto at = text.find(value);
        REQUIRE(at != std::string::npos);
        CHECK(a.min_duration == std::stod(text.substr(at + value.size())));
        ++moves;
      }
      CHECK(moves > 0);
    }
  }
  CHECK(translated >= 164);
}
