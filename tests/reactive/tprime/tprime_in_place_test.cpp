// T' answered in place (issue 30): a binary T' is read through its task view and indexes, so
// the queries T' answers (plan states, seeds, seeds proven hopeless, states near a stored
// recovery) never make a sas::Task; the view is the task it was built from; the recovery
// index finds exactly the stored recoveries that apply; a seed proven hopeless is answered
// from T' and no search finds a way back from it; a state one event from the plan that T'
// did not seed says so, and why.
#include <catch2/catch.hpp>
#include <deque>
#include <fstream>
#include <random>
#include <set>
#include <unordered_set>

#include "core/hash.h"
#include "planner/plan.h"
#include "reactive/observation/observed_state.h"
#include "reactive/repair/answer_json.h"
#include "reactive/team/assist.h"
#include "reactive/tprime/recovery_index.h"
#include "reactive/tprime/seed_proof.h"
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

// A T' extended from `domain` / `problem` and its binary written and mapped back.
struct Both {
  test::TempDir dir;
  TransitionSystem built;
  TransitionSystem mapped;
};

std::unique_ptr<Both> extended(const std::filesystem::path& domain,
                               const std::filesystem::path& problem, ExtendOptions options = {}) {
  const auto planned = test::plan_pddl(domain, problem);
  REQUIRE(planned);
  auto out = std::make_unique<Both>();
  out->built = extend(planned->task, planned->plan, options, planned->pddl);
  write_bytes(out->dir / "ts.mars", ts_to_binary(out->built));
  out->mapped = read_ts_file((out->dir / "ts.mars").string());
  return out;
}

std::unique_ptr<Both> mars_problem(const char* problem) {
  const auto src = test::source_dir();
  ExtendOptions options;
  options.agent = "rover-a";
  return extended(src / "domains/mars/domain.pddl",
                  src / "problems/mars" / (std::string(problem) + ".pddl"), options);
}

// A benchmark problem's T', or null (with a warning) when the benchmarks are absent.
std::unique_ptr<Both> benchmark(const char* domain, const char* problem) {
  const auto dir = test::benchmarks_dir();
  if (!dir) {
    WARN("benchmark folder absent (MARS_BENCHMARKS_DIR): skipped");
    return nullptr;
  }
  ExtendOptions options;
  options.time_limit_s = 20;
  return extended(*dir / domain / "domain.pddl", *dir / domain / (std::string(problem) + ".pddl"),
                  options);
}

// A repair as the agent's own (help, which asks about the other agents' operators, is
// left out: it reads the whole task).
RepairAnswer answer_of(const RepairContext& ctx, std::vector<int> state, int min_rejoin = 0) {
  RepairQuery query;
  query.observation = observation_of_state(std::move(state));
  query.min_rejoin = min_rejoin;
  query.online_budget = 2000;
  query.find_help = false;
  return repair(ctx, query);
}

// The T' states whose own search would show the proof: seeds proven hopeless.
std::vector<int> proven_seeds(const TransitionSystem& ts) {
  std::vector<int> out;
  for (int id = 0; id < ts.num_states(); ++id)
    if (ts.kind_of(id) == StateKind::Exogenous &&
        static_cast<SeedSearch>(ts.seed_search[id]) == SeedSearch::Exhausted)
      out.push_back(id);
  return out;
}

}  // namespace

TEST_CASE("a mapped T' answers plan states, seeds and states near them without a sas::Task",
          "[reactive][tprime-in-place]") {
  for (const char* problem : {"paper", "p03"}) {
    INFO(problem);
    const auto both = mars_problem(problem);
    const TransitionSystem& ts = both->mapped;
    REQUIRE(ts.task_source->mapped());
    const RepairContext ctx(ts);
    int answered = 0;
    for (int id = 0; id < ts.num_states(); ++id) {
      const RepairAnswer a = answer_of(ctx, ts.state(id));
      CHECK(a.state_id == id);
      ++answered;
      // One variable further: a state T' may not hold, answered by lookup or online.
      std::vector<int> moved = ts.state(id);
      const int var = id % ts.num_variables();
      moved[var] = (moved[var] + 1) % ts.view().domain_size(var);
      answer_of(ctx, moved);
    }
    CHECK(answered == ts.num_states());
    CHECK_FALSE(ts.task_source->materialized());
    // Only what needs the whole task makes it: the same task as extend's.
    CHECK(ts.task().operators == both->built.task().operators);
    CHECK(ts.task_source->materialized());
  }
}

TEST_CASE("the task view of a binary T' is the task it was built on",
          "[reactive][tprime-in-place]") {
  std::vector<std::unique_ptr<Both>> systems;
  systems.push_back(mars_problem("p03"));
  if (auto b = benchmark("logistics00", "p03")) systems.push_back(std::move(b));
  for (const auto& both : systems) {
    const sas::Task& task = both->built.task();
    const TaskView& view = both->mapped.view();
    REQUIRE(view.num_variables() == task.num_variables());
    REQUIRE(view.num_operators() == task.num_operators());
    for (int v = 0; v < task.num_variables(); ++v) {
      CHECK(view.variable_name(v) == task.variables[v].name);
      REQUIRE(view.domain_size(v) == task.variables[v].domain_size());
      for (int d = 0; d < view.domain_size(v); ++d)
        CHECK(view.value_name(v, d) == task.variables[v].values[d]);
    }
    std::mt19937 rng(3);
    const std::vector<int> init = task.initial_state;
    for (int op = 0; op < task.num_operators(); ++op) {
      const sas::Operator& o = task.operators[op];
      CHECK(view.operator_name(op) == o.name);
      CHECK(view.cost(op) == o.cost);
      const auto pre = view.preconditions(op);
      CHECK(std::vector<sas::Fact>(pre.begin(), pre.end()) == o.preconditions);
      REQUIRE(view.effects(op).size() == o.effects.size());
      // Applicability and successors on the view are the planner's on the task.
      std::vector<int> state = init;
      for (int v = 0; v < task.num_variables(); ++v)
        if (rng() % 3 == 0) state[v] = static_cast<int>(rng() % task.variables[v].domain_size());
      for (const sas::Fact& f : o.preconditions)
        if (rng() % 2 == 0) state[f.var] = f.value;
      CHECK(is_applicable(view, state, op) == planner::is_applicable(task, state, op));
      CHECK(successor(view, state, op) == planner::successor(task, state, op));
    }
    CHECK(std::vector<sas::Fact>(view.goal().begin(), view.goal().end()) == task.goal);
    CHECK(both->mapped.task_source->digest() == both->built.task_source->digest());
  }
}

TEST_CASE(
    "the recovery index finds every stored recovery a state has the kernel of, and only those",
    "[reactive][tprime-in-place][benchmarks]") {
  auto both = benchmark("rovers", "p04");
  if (!both) return;
  for (const TransitionSystem* ts : {&both->built, &both->mapped}) {
    const RepairContext ctx(*ts);
    const MatchTree& index = ctx.recoveries();
    int indexed = 0, moved_found = 0;
    std::mt19937 rng(11);
    for (int id = 0; id < ts->num_states(); ++id) {
      if (ts->kind_of(id) == StateKind::Plan || ts->next_op[id] < 0 ||
          ts->cost_to_go[id] == kNoPath)
        continue;
      const std::vector<int> state = ts->state(id);
      const std::vector<int> found = recovery_candidates(*ts, index, state);
      // A stored recovery's own start has its kernel.
      CHECK(std::find(found.begin(), found.end(), id) != found.end());
      ++indexed;
      // Every candidate's recovery applies from here and ends where its kernel holds; the
      // candidates come cheapest first.
      for (std::size_t k = 0; k < found.size() && k < 8; ++k) {
        const int t = found[k];
        if (k > 0) CHECK(ts->cost_to_go[found[k - 1]] <= ts->cost_to_go[t]);
        std::vector<int> now = state;
        for (int s = t; ts->next_op[s] >= 0; s = ts->next_state[s]) {
          REQUIRE(is_applicable(ts->view(), now, ts->next_op[s]));
          now = successor(ts->view(), now, ts->next_op[s]);
        }
        CHECK(satisfies(now, ts->kernels[ts->rejoin_step[t]]));
      }
      // Changed where the recovery and its kernel do not look: still found.
      std::vector<int> moved = state;
      const int var = static_cast<int>(rng() % moved.size());
      moved[var] = static_cast<int>(rng() % ts->view().domain_size(var));
      const std::vector<int> near = recovery_candidates(*ts, index, moved);
      bool looks = false;
      for (int s = id; ts->next_op[s] >= 0 && !looks; s = ts->next_state[s]) {
        for (const sas::Fact& f : ts->view().preconditions(ts->next_op[s])) looks |= f.var == var;
        for (const EffectRecord& e : ts->view().effects(ts->next_op[s])) {
          looks |= e.var == var;
          for (const sas::Fact& f : ts->view().conditions(e)) looks |= f.var == var;
        }
      }
      for (const sas::Fact& f : ts->kernels[ts->rejoin_step[id]]) looks |= f.var == var;
      if (!looks) {
        CHECK(std::find(near.begin(), near.end(), id) != near.end());
        ++moved_found;
      }
    }
    CHECK(indexed > 20);
    CHECK(moved_found > 5);
  }
}

TEST_CASE("a seed whose search met every state is answered from T', and no search finds a way back",
          "[reactive][tprime-in-place][benchmarks]") {
  std::vector<std::unique_ptr<Both>> systems;
  systems.push_back(mars_problem("p03"));
  if (auto b = benchmark("depot", "p02")) systems.push_back(std::move(b));
  int proven = 0;
  for (const auto& both : systems) {
    const TransitionSystem& ts = both->mapped;
    const RepairContext ctx(ts);
    const TaskView& task = ts.view();
    for (int id : proven_seeds(ts)) {
      // The proof covers the kernels from the seed's step on, and the earlier ones only when
      // the steps in between are the agent's (else a rejoin there is another question).
      const int i = ts.step[id];
      const bool earlier = proves_no_recovery(ts, id, 0, ts.plan_length(), ctx.agent_mask());
      const RepairAnswer a = answer_of(ctx, ts.state(id), earlier ? 0 : i);
      INFO("seed " << id << " of step " << i << (earlier ? "" : ", rejoining from it on") << ": "
                   << a.reason);
      CHECK((a.status == RepairStatus::NeedsHelp || a.status == RepairStatus::NoHelper));
      CHECK(a.expanded <= 1);  // the start, over T''s own transitions; nothing online
      CHECK_THAT(a.reason, Catch::Contains("met every state"));
      // Breadth first with the agent's operators: when it exhausts the space, no state in it
      // has a kernel the proof covers.
      std::deque<std::vector<int>> open{ts.state(id)};
      std::unordered_set<std::vector<int>, SpanHash> seen{open.front()};
      std::vector<int> applicable;
      bool rejoined = false;
      while (!open.empty() && seen.size() < 20000 && !rejoined) {
        const std::vector<int> s = open.front();
        open.pop_front();
        for (int j = 0; j <= ts.plan_length(); ++j)
          if (proves_no_recovery(ts, id, j, j, ctx.agent_mask()) && satisfies(s, ts.kernels[j]))
            rejoined = true;
        applicable.clear();
        ctx.successors().applicable_operators(s, applicable);
        for (int op : applicable) {
          if (!ctx.agent_mask()[op]) continue;
          std::vector<int> next = successor(task, s, op);
          if (seen.insert(next).second) open.push_back(std::move(next));
        }
      }
      CHECK_FALSE(rejoined);
      ++proven;
    }
    CHECK_FALSE(ts.task_source->materialized());
  }
  CHECK(proven > 0);
}

TEST_CASE("a state one event from a plan state that T' did not seed says so, and why",
          "[reactive][tprime-in-place]") {
  const auto both = mars_problem("paper");
  const TransitionSystem& ts = both->mapped;
  const RepairContext ctx(ts);
  const TaskView& task = ts.view();
  int said = 0;
  for (int i = 0; i < ts.plan_length(); ++i) {
    std::set<int> pre;
    for (const sas::Fact& f : task.preconditions(ts.plan.operators[i])) pre.insert(f.var);
    const std::vector<int> plan_state = ts.state(ts.plan_state_ids[i]);
    for (int var = 0; var < task.num_variables(); ++var) {
      if (pre.count(var) || task.domain_size(var) < 2) continue;
      std::vector<int> state = plan_state;
      state[var] = (state[var] + 1) % task.domain_size(var);
      if (ts.find(state) >= 0) continue;  // T' holds it anyway (a recovery's state)
      RepairQuery query;
      query.observation = observation_of_state(state);
      query.at_step = i;
      query.online_budget = 500;
      const json a = answer_to_json(ts, query, repair(ctx, query));
      INFO(a.dump());
      CHECK(a["located"]["in_ts"] == false);
      if (a["located"]["kind"] != "not-seeded") continue;  // nearer to another plan state
      CHECK(a["located"]["near"]["changed"].size() == 1);
      CHECK_THAT(a["located"]["near"]["why"].get<std::string>(),
                 Catch::Contains("preconditions of the next action"));
      ++said;
    }
  }
  CHECK(said > 0);
  // A state T' seeded keeps its kind, and one far from every plan state is "outside".
  for (int id = 0; id < ts.num_states(); ++id) {
    if (ts.kind_of(id) != StateKind::Exogenous) continue;
    RepairQuery query;
    query.observation = observation_of_state(ts.state(id));
    const json a = answer_to_json(ts, query, repair(ctx, query));
    CHECK(a["located"]["kind"] == "exogenous");
    break;
  }
  std::vector<int> far = ts.state(ts.plan_state_ids[0]);
  for (int var = 0; var < task.num_variables(); ++var)
    far[var] = (far[var] + 1) % task.domain_size(var);
  RepairQuery query;
  query.observation = observation_of_state(far);
  query.online_budget = 100;
  const json a = answer_to_json(ts, query, repair(ctx, query));
  CHECK(a["located"]["kind"] == "outside");
  CHECK_FALSE(a["located"].contains("near"));
}

TEST_CASE("assist answers from the helpers' mapped T's as from T's in memory, reading no task",
          "[reactive][tprime-in-place]") {
  const auto src = test::source_dir();
  const auto planned =
      test::plan_pddl(src / "domains/mars/domain.pddl", src / "problems/mars/team.pddl");
  REQUIRE(planned);
  const std::vector<std::string> team = {"rover-a", "rover-b", "lander-l"};
  test::TempDir dir;
  std::vector<TransitionSystem> built, mapped;
  for (const std::string& agent : team) {
    ExtendOptions options;
    options.agent = agent;
    options.team = team;
    built.push_back(extend(planned->task, planned->plan, options, planned->pddl));
    write_bytes(dir / (agent + ".mars"), ts_to_binary(built.back()));
    mapped.push_back(read_ts_file((dir / (agent + ".mars")).string()));
  }
  const std::string state = (src / "problems/mars/team-blocked.json").string();
  const ObservedAtoms atoms = read_state_json_file(state);
  auto run = [&](const std::vector<TransitionSystem>& systems) {
    std::vector<std::unique_ptr<RepairContext>> contexts;
    for (const TransitionSystem& ts : systems)
      contexts.push_back(std::make_unique<RepairContext>(ts));
    std::vector<HelperInput> helpers;
    for (int k : {1, 2})
      helpers.push_back({contexts[k].get(), contexts[k]->observations().read(atoms, state), "h"});
    ResourceLimits limits(std::nullopt, std::nullopt);
    const AssistAnswer a =
        assist({"rover-a", {"(communicated-rock-data w1)"}}, helpers, {}, limits);
    REQUIRE(a.status == AssistStatus::Helped);
    return std::pair{a.helpers[a.chosen].agent, a.continuation};
  };
  CHECK(run(mapped) == run(built));
  for (const TransitionSystem& ts : mapped) CHECK_FALSE(ts.task_source->materialized());
  // A helper built on another task is refused by its digest, before any name is read.
  const auto other =
      test::plan_pddl(src / "domains/mars/domain.pddl", src / "problems/mars/p03.pddl");
  REQUIRE(other);
  ExtendOptions options;
  options.agent = "rover-a";
  options.team = {"rover-a"};
  const TransitionSystem foreign = extend(other->task, other->plan, options, other->pddl);
  CHECK(foreign.task_source->digest() != mapped[1].task_source->digest());
}
