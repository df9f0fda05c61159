// The binary T' against ts.json and the T' in memory, on the benchmark plans: the same
// answers to the same observed states (given as values and as atoms, on the plan and off
// it, with and without a failed step), and a query that reads only the blocks it needs.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <random>

#include "planner/plan_file.h"
#include "reactive/repair/answer_json.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/ts_binary.h"
#include "reactive/tprime/ts_file.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;
using nlohmann::json;

namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::optional<planner::PlanFile> plan_of(const test::BenchmarkInstance& inst,
                                         const test::TempDir& dir) {
  const std::string path = (dir / "plan.json").string();
  const auto planned = test::run_mars(
      {"plan", inst.domain.string(), inst.problem.string(), "-o", path, "--time-limit", "30s"});
  if (planned.exit_code != 0) return std::nullopt;
  return planner::read_plan_file(path);
}

// The answer as mars prints it, timings aside.
json answer(const RepairContext& ctx, const Observation& observation,
            std::optional<int> failed_step = std::nullopt) {
  RepairQuery query;
  query.observation = observation;
  query.failed_step = failed_step;
  query.online_budget = 200;
  return answer_to_json(ctx.ts(), query, repair(ctx, query));
}

bool same_task(const sas::Task& a, const sas::Task& b) {
  if (a.num_variables() != b.num_variables()) return false;
  for (int v = 0; v < a.num_variables(); ++v)
    if (a.variables[v].name != b.variables[v].name ||
        a.variables[v].values != b.variables[v].values ||
        a.variables[v].axiom_layer != b.variables[v].axiom_layer)
      return false;
  return a.use_metric == b.use_metric && a.mutex_groups == b.mutex_groups &&
         a.initial_state == b.initial_state && a.goal == b.goal && a.operators == b.operators &&
         a.static_atoms == b.static_atoms && a.static_false_atoms == b.static_false_atoms &&
         a.static_predicates == b.static_predicates && a.irrelevant_atoms == b.irrelevant_atoms;
}

}  // namespace

TEST_CASE("binary T', ts.json and T' in memory answer alike on the benchmark plans",
          "[reactive][ts-forms][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  int instances = 0, compared = 0;
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    if (inst.problem_name != "p01" && inst.problem_name != "p02") continue;
    test::TempDir dir;
    const auto plan = plan_of(inst, dir);
    INFO(inst.domain_name << "/" << inst.problem_name);
    if (!plan || plan->plan.operators.empty()) continue;
    ExtendOptions options;
    options.seed_budget = 200;
    const TransitionSystem built =
        extend(plan->task, plan->plan, options, sas::pddl_text_from_source(plan->source));
    write_bytes(dir / "ts.mars", ts_to_binary(built));
    write_bytes(dir / "ts.json", ts_to_json(built).dump());
    const TransitionSystem binary = read_ts_file((dir / "ts.mars").string());
    const TransitionSystem text = read_ts_file((dir / "ts.json").string());
    REQUIRE(binary.num_states() == built.num_states());
    REQUIRE(binary.num_transitions() == built.num_transitions());
    CHECK(same_task(binary.task(), built.task()));
    CHECK(binary.kernels == built.kernels);
    const RepairContext in_memory(built), from_binary(binary), from_text(text);
    CHECK(from_binary.agent_ops() == in_memory.agent_ops());
    ++instances;

    std::mt19937 rng(211);
    const int n = built.plan_length();
    for (int k = 0; k < 24; ++k) {
      const int i = static_cast<int>(rng() % (n + 1));
      std::vector<int> state = built.state(built.plan_state_ids[i]);
      for (int c = 0; c < k % 3; ++c) {  // on the plan, one change, two changes
        const int var = static_cast<int>(rng() % state.size());
        state[var] = static_cast<int>(rng() % built.task().variables[var].domain_size());
      }
      INFO("step " << i << ", changes " << k % 3);
      const Observation values = observation_of_state(state);
      const json expected = answer(in_memory, values);
      CHECK(answer(from_binary, values) == expected);
      CHECK(answer(from_text, values) == expected);
      // As a user gives it: atoms, read by each context's observation reader.
      const ObservedAtoms atoms = test::observed(test::fluent_atoms(built.task(), state));
      const json read = answer(in_memory, in_memory.observations().read(atoms, "state.json"));
      CHECK(answer(from_binary, from_binary.observations().read(atoms, "state.json")) == read);
      CHECK(answer(from_text, from_text.observations().read(atoms, "state.json")) == read);
      if (i < n) {  // a_{i+1} had no effect: the recovery avoids it (T''s own transitions)
        const json failed = answer(in_memory, values, i + 1);
        CHECK(answer(from_binary, values, i + 1) == failed);
        CHECK(answer(from_text, values, i + 1) == failed);
      }
      ++compared;
    }
  }
  CHECK(instances >= 10);
  CHECK(compared >= 240);
}

TEST_CASE("a query on a large binary T' reads only the blocks it needs",
          "[reactive][ts-forms][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  const auto instances = test::benchmark_instances();
  const auto it = std::find_if(instances.begin(), instances.end(), [](const auto& inst) {
    return inst.domain_name == "logistics00" && inst.problem_name == "p02";
  });
  REQUIRE(it != instances.end());
  test::TempDir dir;
  const auto plan = plan_of(*it, dir);
  REQUIRE(plan);
  ExtendOptions options;
  options.prune_unrecoverable = false;  // every state the searches meet: a T' of 10^4 states
  options.max_states = 20000;
  options.seed_budget = 100000;
  const TransitionSystem built = extend(plan->task, plan->plan, options);
  REQUIRE(built.num_states() > 5000);
  write_bytes(dir / "ts.mars", ts_to_binary(built));
  const TransitionSystem ts = read_ts_file((dir / "ts.mars").string());
  REQUIRE(ts.state_check != nullptr);
  REQUIRE(ts.table_check != nullptr);
  CHECK(ts.state_check->blocks_checked() == 0);  // loading reads none of T''s own arrays
  const RepairContext ctx(ts);
  int exogenous = -1;  // a state of the second situation, with its stored recovery
  for (int id = 0; id < built.num_states() && exogenous < 0; ++id)
    if (built.kind_of(id) == StateKind::Exogenous && built.cost_to_go[id] != kNoPath &&
        built.next_op[id] >= 0)
      exogenous = id;
  REQUIRE(exogenous >= 0);
  const json a = answer(ctx, observation_of_state(built.state(exogenous)));
  CHECK(a["status"] == "repaired");
  INFO("blocks of the packed states read: " << ts.state_check->blocks_checked() << " of "
                                            << ts.state_check->blocks());
  CHECK(ts.state_check->blocks() >= 8);
  CHECK(ts.state_check->blocks_checked() * 4 <= ts.state_check->blocks());
  CHECK(ts.table_check->blocks_checked() * 4 <= ts.table_check->blocks());
  ts.check_all();  // and every block is sound
  CHECK(ts.state_check->blocks_checked() == ts.state_check->blocks());
}

// extend's seed searches may run ahead on other threads but enter T' in seed order: T' must
// not depend on the number of threads (only its own timing may differ).
TEST_CASE("T' is the same for one thread and several on the benchmark plans",
          "[reactive][extend][benchmarks]") {
  if (!test::benchmarks_dir()) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return;
  }
  // A few domains with their threads' seeds interleaving (the rest take minutes).
  const std::vector<std::string> domains = {"rovers", "logistics00", "depot", "satellite"};
  int compared = 0;
  for (const test::BenchmarkInstance& inst : test::benchmark_instances()) {
    if (std::find(domains.begin(), domains.end(), inst.domain_name) == domains.end()) continue;
    if (inst.problem_name != "p03") continue;
    test::TempDir dir;
    const auto plan = plan_of(inst, dir);
    INFO(inst.domain_name << "/" << inst.problem_name);
    if (!plan || plan->plan.operators.empty()) continue;
    json forms[2];
    for (int k = 0; k < 2; ++k) {
      ExtendOptions options;
      options.seed_budget = 200;
      options.threads = k == 0 ? 1 : 3;
      forms[k] = ts_to_json(
          extend(plan->task, plan->plan, options, sas::pddl_text_from_source(plan->source)));
      forms[k]["figures"].erase("seconds");
    }
    CHECK(forms[0] == forms[1]);
    ++compared;
  }
  CHECK(compared == 4);
}
