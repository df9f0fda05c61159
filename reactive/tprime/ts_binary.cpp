#include "reactive/tprime/ts_binary.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_map>

#include "core/error.h"
#include "reactive/agents/agents.h"
#include "reactive/tprime/binary_sections.h"
#include "reactive/tprime/ts_meta.h"

namespace mars::reactive {
namespace {

using i32 = std::int32_t;
using i64 = std::int64_t;

// The scalars of T' (options, figures, the PDDL's names and texts as string numbers), in
// the one order the writer and the reader walk: section "scalars", one i64 each.
template <typename TS, typename F>
void for_each_scalar(TS& ts, F&& f) {
  f("use_metric", ts.task.use_metric);
  f("plan_cost", ts.plan.cost);
  f("agent", ts.options.agent);
  f("rejoin", ts.options.rejoin);
  f("match", ts.options.match);
  f("seed_budget", ts.options.seed_budget);
  f("max_states", ts.options.max_states);
  f("first_situation", ts.options.first_situation);
  f("exogenous", ts.options.exogenous);
  f("events", ts.options.events);
  f("static_events", ts.options.static_events);
  f("prune_unrecoverable", ts.options.prune_unrecoverable);
  f("domain_file", ts.pddl.domain_file);
  f("problem_file", ts.pddl.problem_file);
  f("domain_text", ts.pddl.domain);
  f("problem_text", ts.pddl.problem);
  auto& fig = ts.figures;
  f("seeds_no_effect", fig.seeds_no_effect);
  f("seeds_exogenous", fig.seeds_exogenous);
  f("seeds_connected", fig.seeds_connected);
  f("seeds_unconnected", fig.seeds_unconnected);
  f("seeds_budget_hit", fig.seeds_budget_hit);
  f("seeds_untried", fig.seeds_untried);
  f("expansions", fig.expansions);
  f("states_pruned", fig.states_pruned);
  f("transitions_pruned", fig.transitions_pruned);
  f("state_budget_hit", fig.state_budget_hit);
  f("time_limit_hit", fig.time_limit_hit);
  f("memory_limit_hit", fig.memory_limit_hit);
  f("seconds", fig.seconds);
  f("static_variables", fig.static_variables);
  // A failure model's figures (reactive/tprime/model_seeds.h); `model` false without one.
  f("failure_pairs", ts.options.failure_pairs);
  auto& fail = fig.failures;
  f("failures_model", fail.model);
  f("failures_path", fail.path);
  f("failures_event_instances", fail.event_instances);
  f("failures_mass", fail.mass);
  f("failures_covered", fail.covered);
  f("failures_harmless", fail.harmless);
  f("failures_outside", fail.outside);
  f("failures_no_effect_mass", fail.no_effect_mass);
  f("failures_no_effect_around", fail.no_effect_around);
  f("failures_single_seeds", fail.single_seeds);
  f("failures_pair_seeds", fail.pair_seeds);
  f("failures_pair_mass", fail.pair_mass);
  f("failures_pair_seeded", fail.pair_seeded);
  f("failures_pair_covered", fail.pair_covered);
}

// The lists of names, each a section of string numbers.
template <typename TS, typename F>
void for_each_name_list(TS& ts, F&& f) {
  f("team", ts.options.team);
  f("exogenous_preds", ts.options.exogenous_predicates);
  f("static_atoms", ts.task.static_atoms);
  f("static_false", ts.task.static_false_atoms);
  f("static_preds", ts.task.static_predicates);
  f("irrelevant", ts.task.irrelevant_atoms);
  // Before the per-state fields: seed_event's range is its size.
  f("seed_labels", ts.seed_labels);
}

constexpr int kVariableInts = 3;  // name, axiom layer, domain size
constexpr int kOperatorInts = 6;  // name, cost, #pre, #effects, #static_true, #static_false
constexpr int kEffectInts = 3;    // var, value, #conditions
constexpr int kStepInts =
    10;  // no-effect then exogenous: seeds, tried, connected, unconnected, cut
constexpr int kAtomVarInts = 3;     // default value, static predicate, static atom text
constexpr int kAtomStaticInts = 3;  // text, index, predicate

// ---------------------------------------------------------------------------------------
// Writing

class Strings {
 public:
  i32 id(std::string_view text) {
    auto it = ids_.find(std::string(text));
    if (it != ids_.end()) return it->second;
    const i32 id = table_.add(text);
    ids_.emplace(std::string(text), id);
    return id;
  }
  const StringTable& table() const { return table_; }

 private:
  StringTable table_;
  std::unordered_map<std::string, i32> ids_;
};

struct ScalarWriter {
  Strings& strings;
  std::vector<i64>& out;
  void operator()(const char*, bool v) { out.push_back(v ? 1 : 0); }
  void operator()(const char*, int v) { out.push_back(v); }
  void operator()(const char*, long long v) { out.push_back(v); }
  void operator()(const char*, double v) {
    i64 bits;
    std::memcpy(&bits, &v, sizeof bits);
    out.push_back(bits);
  }
  void operator()(const char*, const std::string& v) { out.push_back(strings.id(v)); }
  template <typename E>
  requires std::is_enum_v<E>
  void operator()(const char*, E v) { out.push_back(static_cast<i64>(v)); }
};

void put_facts(std::vector<i32>& out, const std::vector<sas::Fact>& facts) {
  for (const sas::Fact& f : facts) out.insert(out.end(), {f.var, f.value});
}

void write_task(const sas::Task& task, Strings& strings, SectionWriter& w) {
  std::vector<i32> variables, value_names;
  for (const sas::Variable& v : task.variables) {
    variables.insert(variables.end(), {strings.id(v.name), v.axiom_layer, v.domain_size()});
    for (const std::string& name : v.values) value_names.push_back(strings.id(name));
  }
  std::vector<i32> operators, pre, effects, conditions, static_true, static_false;
  for (const sas::Operator& op : task.operators) {
    operators.insert(operators.end(),
                     {strings.id(op.name), op.cost, static_cast<i32>(op.preconditions.size()),
                      static_cast<i32>(op.effects.size()), static_cast<i32>(op.static_true.size()),
                      static_cast<i32>(op.static_false.size())});
    put_facts(pre, op.preconditions);
    for (const sas::Effect& e : op.effects) {
      effects.insert(effects.end(), {e.var, e.value, static_cast<i32>(e.conditions.size())});
      put_facts(conditions, e.conditions);
    }
    static_true.insert(static_true.end(), op.static_true.begin(), op.static_true.end());
    static_false.insert(static_false.end(), op.static_false.begin(), op.static_false.end());
  }
  std::vector<i32> mutex_sizes, mutex_facts, goal;
  for (const sas::MutexGroup& g : task.mutex_groups) {
    mutex_sizes.push_back(static_cast<i32>(g.facts.size()));
    put_facts(mutex_facts, g.facts);
  }
  put_facts(goal, task.goal);
  w.add("variables", variables);
  w.add("value_names", value_names);
  w.add("operators", operators);
  w.add("preconditions", pre);
  w.add("effects", effects);
  w.add("conditions", conditions);
  w.add("op_static_true", static_true);
  w.add("op_static_false", static_false);
  w.add("mutex_sizes", mutex_sizes);
  w.add("mutex_facts", mutex_facts);
  w.add("initial_state", task.initial_state);
  w.add("goal", goal);
}

void write_atom_index(const AtomIndex& index, Strings& strings, SectionWriter& w) {
  auto global = [&](i32 id) { return id < 0 ? id : strings.id(index.strings[id]); };
  std::vector<i32> entries, vars, statics;
  for (const AtomIndex::Entry& e : index.entries.span())
    entries.insert(entries.end(), {global(e.key), e.kind, e.a, e.b});
  for (std::size_t v = 0; v < index.default_value.size(); ++v)
    vars.insert(vars.end(), {index.default_value[v], index.static_var_predicate[v],
                             global(index.static_var_atom[v])});
  for (std::size_t i = 0; i < index.static_atom_text.size(); ++i)
    statics.insert(statics.end(), {global(index.static_atom_text[i]), index.static_atom_index[i],
                                   index.static_atom_predicate[i]});
  w.add("atom_entries", entries);
  w.add("atom_vars", vars);
  w.add("atom_statics", statics);
  w.add("atom_predicates", index.predicate_has_atoms.span());
}

}  // namespace

std::string ts_to_binary(const TransitionSystem& ts) {
  ts.check_all();
  SectionWriter w;
  Strings strings;
  const std::string meta = ts_summary_to_json(ts).dump();  // for people and tools, not mars
  w.add("meta", meta.data(), 1, meta.size());

  std::vector<i64> scalars;
  for_each_scalar(ts, ScalarWriter{strings, scalars});
  w.add("scalars", scalars);
  for_each_name_list(ts, [&](const char* name, const std::vector<std::string>& names) {
    std::vector<i32> ids;
    for (const std::string& n : names) ids.push_back(strings.id(n));
    w.add(name, ids);
  });
  write_task(ts.task, strings, w);

  w.add("plan", ts.plan.operators);
  w.add("plan_states", ts.plan_state_ids);
  w.add("suffix_cost", ts.suffix_cost);
  std::vector<i32> kernel_sizes, kernel_facts;
  for (const PartialState& k : ts.kernels) {
    kernel_sizes.push_back(static_cast<i32>(k.size()));
    put_facts(kernel_facts, k);
  }
  w.add("kernel_sizes", kernel_sizes);
  w.add("kernel_facts", kernel_facts);
  std::vector<i32> steps;
  for (const StepFigures& s : ts.figures.steps)
    for (const SeedCounts* c : {&s.no_effect, &s.exogenous})
      steps.insert(steps.end(), {c->seeds, c->tried, c->connected, c->unconnected, c->cut});
  w.add("figure_steps", steps);
  w.add("agent_ops",
        ts.agent_ops ? *ts.agent_ops : agent_operators(ts.task, ts.options.agent, ts.options.team));
  write_atom_index(ts.atom_index ? *ts.atom_index : *build_atom_index(ts.task), strings, w);
  const planner::SuccessorGenerator::Arrays successors =
      planner::SuccessorGenerator(ts.task).arrays();
  w.add("succ_nodes", successors.nodes);
  w.add("succ_children", successors.children);
  w.add("succ_operators", successors.operators);

  // T' itself, checked a block at a time when read.
  const auto storage = ts.states->storage();
  w.add_blocks("states", storage.data(), sizeof(planner::PackedWord), storage.size(),
               static_cast<std::size_t>(ts.packer->num_words()));
  const auto table = ts.states->table();
  w.add_blocks("state_table", table.data(), sizeof(planner::StateId), table.size());
  auto add_column = [&](const char* name, const auto& column) {
    const auto span = column.span();
    w.add_blocks(name, span.data(), sizeof(typename std::decay_t<decltype(column)>::value_type),
                 span.size());
  };
  add_column("out_begin", ts.out_begin);
  add_column("edge_to", ts.edge_to);
  add_column("edge_op", ts.edge_op);
  for_each_state_field(ts, [&](const char* name, const auto& column, long long, long long) {
    add_column(name, column);
  });

  // The string table last: every name above has its number by now.
  w.add("string_at", strings.table().offsets());
  w.add("strings", strings.table().chars());
  return w.finish(kTsBinaryVersion, static_cast<std::uint32_t>(ts.packer->num_words()),
                  static_cast<std::uint64_t>(ts.num_states()),
                  static_cast<std::uint64_t>(ts.num_transitions()));
}

bool is_ts_binary_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  return in.read(magic.data(), magic.size()) && magic == kTsMagic;
}

// ---------------------------------------------------------------------------------------
// Reading

namespace {

// What a mapped T' keeps for later: the reader (the mapping and the block checks).
class MappedParts final : public StoredParts {
 public:
  explicit MappedParts(std::unique_ptr<SectionReader> reader) : reader_(std::move(reader)) {}
  SectionReader& reader() const { return *reader_; }

  std::unique_ptr<planner::SuccessorGenerator> successors(const sas::Task& task) const override {
    for (const char* name : {"succ_nodes", "succ_children", "succ_operators"})
      reader_->check_whole(name);
    const auto any = SectionReader::kAnyCount;
    try {
      return std::make_unique<planner::SuccessorGenerator>(
          task, reader_->unchecked<i32>("succ_nodes", any),
          reader_->unchecked<i32>("succ_children", any),
          reader_->unchecked<i32>("succ_operators", any));
    } catch (const std::invalid_argument& e) {
      reader_->fail(fmt::format("sections 'succ_*': {}", e.what()));
    }
  }

 private:
  std::unique_ptr<SectionReader> reader_;
};

// Reads the sections checked whole at load into T', with every index they hold checked.
class Loader {
 public:
  Loader(SectionReader& r, TransitionSystem& ts) : r_(r), ts_(ts) {}

  void strings() {
    const auto at = r_.whole<std::uint64_t>("string_at", SectionReader::kAnyCount);
    const auto chars = r_.whole<char>("strings", SectionReader::kAnyCount);
    if (at.empty() || at[0] != 0 || at.back() != chars.size())
      r_.fail("section 'string_at': does not span the strings");
    for (std::size_t i = 1; i < at.size(); ++i)
      if (at[i] < at[i - 1]) r_.fail("section 'string_at': not increasing");
    strings_.view(at, chars);
  }

  std::string text(i64 id, const char* where) const {
    if (id < 0 || id >= strings_.size())
      r_.fail(fmt::format("section '{}': string {} out of range", where, id));
    return strings_.text(static_cast<int>(id));
  }

  void scalars() {
    std::size_t count = 0;
    for_each_scalar(ts_, [&](const char*, auto&) { ++count; });
    const auto values = r_.whole<i64>("scalars", count);
    std::size_t k = 0;
    for_each_scalar(ts_,
                    [&](const char* name, auto& field) { read_scalar(name, values[k++], field); });
    for_each_name_list(ts_, [&](const char* name, std::vector<std::string>& names) {
      for (i32 id : r_.whole<i32>(name, SectionReader::kAnyCount)) names.push_back(text(id, name));
    });
  }

  void task() {
    sas::Task& task = ts_.task;
    const auto vars = r_.whole<i32>("variables", SectionReader::kAnyCount);
    const auto value_names = r_.whole<i32>("value_names", SectionReader::kAnyCount);
    if (vars.size() % kVariableInts != 0) r_.fail("section 'variables': not whole records");
    std::size_t next_value = 0;
    task.variables.resize(vars.size() / kVariableInts);
    for (std::size_t v = 0; v < task.variables.size(); ++v) {
      sas::Variable& var = task.variables[v];
      var.name = text(vars[v * kVariableInts], "variables");
      var.axiom_layer = vars[v * kVariableInts + 1];
      const i32 domain = vars[v * kVariableInts + 2];
      if (domain < 1 || static_cast<std::size_t>(domain) > value_names.size() - next_value)
        r_.fail(fmt::format("section 'variables': variable {} has {} values", v, domain));
      var.values.reserve(domain);
      for (i32 d = 0; d < domain; ++d)
        var.values.push_back(text(value_names[next_value++], "value_names"));
    }
    if (next_value != value_names.size()) r_.fail("section 'value_names': values left over");

    const auto ops = r_.whole<i32>("operators", SectionReader::kAnyCount);
    Cursor pre(r_, "preconditions"), effects(r_, "effects"), conditions(r_, "conditions"),
        static_true(r_, "op_static_true"), static_false(r_, "op_static_false");
    if (ops.size() % kOperatorInts != 0) r_.fail("section 'operators': not whole records");
    task.operators.resize(ops.size() / kOperatorInts);
    for (std::size_t o = 0; o < task.operators.size(); ++o) {
      const i32* rec = ops.data() + o * kOperatorInts;
      sas::Operator& op = task.operators[o];
      op.name = text(rec[0], "operators");
      op.cost = rec[1];
      if (op.cost < 0)
        r_.fail(fmt::format("section 'operators': operator {} costs {}", o, op.cost));
      facts(pre, rec[2], op.preconditions, true);
      const auto effect_records = effects.take(rec[3], kEffectInts);
      op.effects.resize(rec[3]);
      for (i32 e = 0; e < rec[3]; ++e) {
        sas::Effect& effect = op.effects[e];
        effect.var = effect_records[e * kEffectInts];
        effect.value = effect_records[e * kEffectInts + 1];
        check_fact({effect.var, effect.value}, "effects");
        facts(conditions, effect_records[e * kEffectInts + 2], effect.conditions, false);
      }
      indices(static_true, rec[4], task.static_atoms.size(), op.static_true);
      indices(static_false, rec[5], task.static_false_atoms.size(), op.static_false);
    }
    for (const Cursor* c : {&pre, &effects, &conditions, &static_true, &static_false}) c->finish();

    Cursor mutex(r_, "mutex_facts");
    for (i32 size : r_.whole<i32>("mutex_sizes", SectionReader::kAnyCount)) {
      task.mutex_groups.emplace_back();
      facts(mutex, size, task.mutex_groups.back().facts, false);
    }
    mutex.finish();
    const auto init = r_.whole<i32>("initial_state", task.variables.size());
    task.initial_state.assign(init.begin(), init.end());
    for (int v = 0; v < task.num_variables(); ++v)
      check_fact({v, task.initial_state[v]}, "initial_state");
    Cursor goal(r_, "goal");
    facts(goal, static_cast<i64>(goal.size() / 2), task.goal, true);
    goal.finish();
  }

  void plan() {
    const sas::Task& task = ts_.task;
    const auto plan = r_.whole<i32>("plan", SectionReader::kAnyCount);
    for (i32 op : plan)
      if (op < 0 || op >= task.num_operators()) r_.fail("section 'plan': operator out of range");
    ts_.plan.operators.assign(plan.begin(), plan.end());
    const std::uint64_t n = plan.size();
    const std::uint64_t count = r_.header().num_states;
    const auto plan_states = r_.whole<i32>("plan_states", n + 1);
    for (i32 id : plan_states)
      if (id < 0 || static_cast<std::uint64_t>(id) >= count)
        r_.fail("section 'plan_states': a state id is out of range");
    ts_.plan_state_ids.assign(plan_states.begin(), plan_states.end());
    const auto suffix = r_.whole<i64>("suffix_cost", n + 1);
    long long cost = 0;
    for (std::size_t i = n + 1; i-- > 0;) {
      if (i < n) cost += task.operators[plan[i]].cost;
      if (suffix[i] != cost) r_.fail("section 'suffix_cost': not the plan's costs");
    }
    ts_.suffix_cost.assign(suffix.begin(), suffix.end());
    if (ts_.plan.cost != cost) r_.fail("section 'scalars': plan_cost is not the plan's cost");

    const auto sizes = r_.whole<i32>("kernel_sizes", n + 1);
    Cursor kernel_facts(r_, "kernel_facts");
    ts_.kernels.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) facts(kernel_facts, sizes[i], ts_.kernels[i], true);
    kernel_facts.finish();

    const auto steps = r_.whole<i32>("figure_steps", SectionReader::kAnyCount);
    if (steps.size() % kStepInts != 0 || steps.size() / kStepInts > n)
      r_.fail("section 'figure_steps': not one record per plan step");
    for (std::size_t s = 0; s < steps.size(); s += kStepInts) {
      auto counts = [&](std::size_t k) {
        return SeedCounts{steps[k], steps[k + 1], steps[k + 2], steps[k + 3], steps[k + 4]};
      };
      ts_.figures.steps.push_back({counts(s), counts(s + 5)});
    }
    const auto agent_ops = r_.whole<i32>("agent_ops", SectionReader::kAnyCount);
    for (std::size_t k = 0; k < agent_ops.size(); ++k)
      if (agent_ops[k] < 0 || agent_ops[k] >= task.num_operators() ||
          (k > 0 && agent_ops[k] <= agent_ops[k - 1]))
        r_.fail("section 'agent_ops': not increasing operators");
    ts_.agent_ops.emplace(agent_ops.begin(), agent_ops.end());
  }

  // The observation reader's tables, read in place.
  std::shared_ptr<const AtomIndex> atom_index(const std::shared_ptr<const StoredParts>& owner) {
    const sas::Task& task = ts_.task;
    auto index = std::make_shared<AtomIndex>();
    index->strings.view(strings_.offsets(), strings_.chars());
    const auto any = SectionReader::kAnyCount;
    const auto raw = r_.whole<i32>("atom_entries", any);
    if (raw.size() % 4 != 0) r_.fail("section 'atom_entries': not whole records");
    const std::span<const AtomIndex::Entry> entries(
        reinterpret_cast<const AtomIndex::Entry*>(raw.data()), raw.size() / 4);
    const long long vars = task.num_variables();
    const long long statics = static_cast<long long>(task.static_atoms.size());
    const long long predicates = static_cast<long long>(task.static_predicates.size());
    for (const AtomIndex::Entry& e : entries) {
      bool fits = e.key >= 0 && e.key < strings_.size();
      switch (static_cast<AtomIndex::Kind>(e.kind)) {
        case AtomIndex::Kind::Value:
          fits =
              fits && e.a >= 0 && e.a < vars && e.b >= 0 && e.b < task.variables[e.a].domain_size();
          break;
        case AtomIndex::Kind::StaticAtom:
          fits = fits && in(e.a, 0, statics - 1) && in(e.b, -1, predicates - 1);
          break;
        case AtomIndex::Kind::StaticFalse:
          fits = fits && in(e.a, 0, static_cast<long long>(task.static_false_atoms.size()) - 1);
          break;
        case AtomIndex::Kind::Irrelevant:
          fits = fits && in(e.a, 0, static_cast<long long>(task.irrelevant_atoms.size()) - 1);
          break;
        case AtomIndex::Kind::StaticPredicate:
          fits = fits && in(e.a, 0, predicates - 1);
          break;
        default:
          fits = false;
      }
      if (!fits) r_.fail("section 'atom_entries': an entry out of range");
    }
    index->entries.view(entries);
    const auto atom_vars =
        r_.whole<i32>("atom_vars", static_cast<std::uint64_t>(vars) * kAtomVarInts);
    std::vector<i32> default_value, var_predicate, var_atom;
    for (long long v = 0; v < vars; ++v) {
      const i32* rec = atom_vars.data() + v * kAtomVarInts;
      if (!in(rec[0], -1, task.variables[v].domain_size() - 1) || !in(rec[1], -1, predicates - 1) ||
          !in(rec[2], rec[1] >= 0 ? 0 : -1, strings_.size() - 1))
        r_.fail("section 'atom_vars': a value out of range");
      default_value.push_back(rec[0]);
      var_predicate.push_back(rec[1]);
      var_atom.push_back(rec[2]);
    }
    const auto atom_statics =
        r_.whole<i32>("atom_statics", static_cast<std::uint64_t>(statics) * kAtomStaticInts);
    std::vector<i32> text_of, index_of, predicate_of;
    for (long long i = 0; i < statics; ++i) {
      const i32* rec = atom_statics.data() + i * kAtomStaticInts;
      if (!in(rec[0], 0, strings_.size() - 1) || !in(rec[1], -1, statics - 1) ||
          !in(rec[2], -1, predicates - 1))
        r_.fail("section 'atom_statics': a value out of range");
      text_of.push_back(rec[0]);
      index_of.push_back(rec[1]);
      predicate_of.push_back(rec[2]);
    }
    index->default_value.assign(std::move(default_value));
    index->static_var_predicate.assign(std::move(var_predicate));
    index->static_var_atom.assign(std::move(var_atom));
    index->static_atom_text.assign(std::move(text_of));
    index->static_atom_index.assign(std::move(index_of));
    index->static_atom_predicate.assign(std::move(predicate_of));
    index->predicate_has_atoms.view(
        r_.whole<i32>("atom_predicates", static_cast<std::uint64_t>(predicates)));
    // Its views point into the mapping: the index and the mapping live and go together (the
    // aliasing constructor alone would own the mapping and leak the index).
    struct WithMapping {
      std::shared_ptr<const StoredParts> mapping;
      AtomIndex index;
    };
    auto both = std::make_shared<WithMapping>(WithMapping{owner, std::move(*index)});
    return std::shared_ptr<const AtomIndex>(both, &both->index);
  }

 private:
  // Reads consecutive records of one section.
  class Cursor {
   public:
    Cursor(const SectionReader& r, const char* name)
        : r_(r), name_(name), values_(r.whole<i32>(name, SectionReader::kAnyCount)) {}
    std::span<const i32> take(i64 records, int ints) {
      const std::size_t want = static_cast<std::size_t>(records) * static_cast<std::size_t>(ints);
      if (records < 0 || want > values_.size() - at_)
        r_.fail(fmt::format("section '{}': shorter than its records say", name_));
      const auto out = values_.subspan(at_, want);
      at_ += want;
      return out;
    }
    std::size_t size() const { return values_.size(); }
    void finish() const {
      if (at_ != values_.size()) r_.fail(fmt::format("section '{}': values left over", name_));
    }

   private:
    const SectionReader& r_;
    const char* name_;
    std::span<const i32> values_;
    std::size_t at_ = 0;
  };

  static bool in(long long v, long long lo, long long hi) { return v >= lo && v <= hi; }

  void check_fact(const sas::Fact& f, const char* where) const {
    const sas::Task& task = ts_.task;
    if (f.var < 0 || f.var >= task.num_variables() || f.value < 0 ||
        f.value >= task.variables[f.var].domain_size())
      r_.fail(fmt::format("section '{}': fact ({}, {}) out of range", where, f.var, f.value));
  }

  // `count` facts; `sorted`: by variable, one per variable (preconditions, goal, kernels).
  void facts(Cursor& c, i64 count, std::vector<sas::Fact>& out, bool sorted) const {
    const auto values = c.take(count, 2);
    out.resize(static_cast<std::size_t>(count));
    for (i64 k = 0; k < count; ++k) {
      out[k] = {values[2 * k], values[2 * k + 1]};
      check_fact(out[k], "facts");
      if (sorted && k > 0 && out[k].var <= out[k - 1].var)
        r_.fail("facts not sorted by variable, one per variable");
    }
  }

  void indices(Cursor& c, i64 count, std::size_t size, std::vector<int>& out) const {
    const auto values = c.take(count, 1);
    for (i32 v : values)
      if (v < 0 || static_cast<std::size_t>(v) >= size) r_.fail("a static atom out of range");
    out.assign(values.begin(), values.end());
  }

  void read_scalar(const char* name, i64 v, bool& field) const {
    if (v != 0 && v != 1) bad_scalar(name, v);
    field = v == 1;
  }
  void read_scalar(const char* name, i64 v, int& field) const {
    if (v < INT32_MIN || v > INT32_MAX) bad_scalar(name, v);
    field = static_cast<int>(v);
  }
  void read_scalar(const char*, i64 v, long long& field) const { field = v; }
  void read_scalar(const char*, i64 v, double& field) const { std::memcpy(&field, &v, sizeof v); }
  void read_scalar(const char* name, i64 v, std::string& field) const { field = text(v, name); }
  void read_scalar(const char* name, i64 v, Rejoin& field) const {
    field = enum_of<Rejoin>(name, v, 1);
  }
  void read_scalar(const char* name, i64 v, Match& field) const {
    field = enum_of<Match>(name, v, 1);
  }
  void read_scalar(const char* name, i64 v, Events& field) const {
    field = enum_of<Events>(name, v, 1);
  }
  void read_scalar(const char* name, i64 v, StaticEvents& field) const {
    field = enum_of<StaticEvents>(name, v, 2);
  }
  template <typename E>
  E enum_of(const char* name, i64 v, i64 max) const {
    if (v < 0 || v > max) bad_scalar(name, v);
    return static_cast<E>(v);
  }
  [[noreturn]] void bad_scalar(const char* name, i64 v) const {
    r_.fail(fmt::format("section 'scalars': {} is {}, out of range", name, v));
  }

  SectionReader& r_;
  TransitionSystem& ts_;
  StringTable strings_;
};

// The hash table's size: a power of two above the state count (the registry's invariant).
std::uint64_t table_size(const SectionReader& r, std::uint64_t count) {
  const std::uint64_t size =
      r.unchecked<planner::StateId>("state_table", SectionReader::kAnyCount).size();
  if (size <= count || (size & (size - 1)) != 0)
    r.fail("section 'state_table': its size is not a power of two above the state count");
  return size;
}

// Every value of `values[first, end)` in [lo, hi].
template <typename T>
void check_range(const std::string& path, const char* name, std::span<const T> values,
                 std::size_t first, std::size_t end, long long lo, long long hi) {
  for (std::size_t i = first; i < end; ++i)
    if (static_cast<long long>(values[i]) < lo || static_cast<long long>(values[i]) > hi)
      throw InputError::in_file(
          path, fmt::format("section '{}'[{}]: {} is out of range [{}, {}] (a binary T' from "
                            "`mars extend`, damaged? extend again)",
                            name, i, static_cast<long long>(values[i]), lo, hi));
}

}  // namespace

TransitionSystem read_ts_binary(const std::string& path) {
  auto reader = std::make_unique<SectionReader>(path, kTsBinaryVersion);
  SectionReader& r = *reader;
  const SectionFileHeader& header = r.header();
  auto parts = std::make_shared<MappedParts>(std::move(reader));
  TransitionSystem ts;
  ts.stored = parts;

  Loader load(r, ts);
  load.strings();
  load.scalars();
  load.task();
  load.plan();
  ts.atom_index = load.atom_index(parts);

  const sas::Task& task = ts.task;
  std::vector<int> sizes;
  for (const sas::Variable& v : task.variables) sizes.push_back(v.domain_size());
  ts.packer = std::make_unique<planner::IntPacker>(sizes);
  const std::uint64_t count = header.num_states;
  const std::uint64_t words = static_cast<std::uint64_t>(ts.packer->num_words());
  if (header.words_per_state != words)
    r.fail(
        fmt::format("{} words per state, the task packs into {}", header.words_per_state, words));
  if (count > (1ULL << 31) - 1 || header.num_transitions > (1ULL << 40) ||
      count < ts.plan_state_ids.size())
    r.fail("implausible sizes in the header");

  // Every packed value must be a value of its variable; a variable whose domain fills its
  // bits cannot hold any other, so only the others are read.
  std::vector<int> partial;
  for (int v = 0; v < task.num_variables(); ++v)
    if ((sizes[v] & (sizes[v] - 1)) != 0) partial.push_back(v);
  const planner::IntPacker* packer = ts.packer.get();
  const auto states = r.blocks<planner::PackedWord>(
      "states", count, words,
      [path, packer, partial, sizes, words](std::span<const planner::PackedWord> all,
                                            std::size_t first, std::size_t end) {
        for (std::size_t s = first; s < end; ++s)
          for (int v : partial)
            if (packer->get(all.data() + s * words, v) >= sizes[v])
              throw InputError::in_file(
                  path, fmt::format("section 'states': state {} has value {} for variable {} of "
                                    "{} values (a binary T' from `mars extend`, damaged? extend "
                                    "again)",
                                    s, packer->get(all.data() + s * words, v), v, sizes[v]));
      });
  const long long last_id = static_cast<long long>(count) - 1;
  const auto table = r.blocks<planner::StateId>(
      "state_table", table_size(r, count), 1,
      [path, last_id](std::span<const planner::StateId> all, std::size_t first, std::size_t end) {
        check_range(path, "state_table", all, first, end, -1, last_id);
      });
  ts.states = std::make_unique<planner::StateRegistry>(*ts.packer, states.first, table.first);
  ts.state_check = states.second;
  ts.table_check = table.second;

  const long long edges = static_cast<long long>(header.num_transitions);
  const long long ops = task.num_operators();
  const auto out_begin = r.blocks<long long>(
      "out_begin", count + 1, 1,
      [path, edges](std::span<const long long> all, std::size_t first, std::size_t end) {
        check_range(path, "out_begin", all, first, end, 0, edges);
        for (std::size_t s = first + 1; s < end; ++s)
          if (all[s] < all[s - 1])
            throw InputError::in_file(path,
                                      "section 'out_begin': not increasing (a binary T' "
                                      "from `mars extend`, damaged? extend again)");
        if ((first == 0 && all[0] != 0) || (end == all.size() && all[end - 1] != edges))
          throw InputError::in_file(path, "section 'out_begin': does not span the transitions");
      });
  ts.out_begin.view(out_begin.first, out_begin.second);
  auto lazy_column = [&](const char* name, auto& column, std::uint64_t size, long long lo,
                         long long hi) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    const auto values = r.blocks<T>(
        name, size, 1,
        [path, name, lo, hi](std::span<const T> all, std::size_t first, std::size_t end) {
          check_range(path, name, all, first, end, lo, hi);
        });
    column.view(values.first, values.second);
  };
  lazy_column("edge_to", ts.edge_to, static_cast<std::uint64_t>(edges), 0, last_id);
  lazy_column("edge_op", ts.edge_op, static_cast<std::uint64_t>(edges), 0, ops - 1);
  for_each_state_field(ts, [&](const char* name, auto& column, long long lo, long long hi) {
    lazy_column(name, column, count, lo, hi);
  });
  return ts;
}

}  // namespace mars::reactive
