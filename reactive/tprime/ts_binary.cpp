#include "reactive/tprime/ts_binary.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "reactive/agents/agents.h"
#include "reactive/tprime/binary_sections.h"
#include "reactive/tprime/near_plan.h"
#include "reactive/tprime/recovery_index.h"
#include "reactive/tprime/ts_meta.h"

namespace mars::reactive {
namespace {

using i32 = std::int32_t;
using i64 = std::int64_t;
constexpr auto kAny = SectionReader::kAnyCount;

// The scalars of T' (options, figures, the PDDL's names and texts as string numbers), in
// the one order the writer and the reader walk: section "scalars", one i64 each.
template <typename TS, typename Bool, typename F>
void for_each_scalar(TS& ts, Bool& use_metric, F&& f) {
  f("use_metric", use_metric);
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

// The lists of names read into memory at load, each a section of string numbers (short:
// the team, the predicates events were restricted to, a failure model's events).
template <typename TS, typename F>
void for_each_name_list(TS& ts, F&& f) {
  f("team", ts.options.team);
  f("exogenous_preds", ts.options.exogenous_predicates);
  // Before the per-state fields: seed_event's range is its size.
  f("seed_labels", ts.seed_labels);
}

constexpr int kStepInts =
    10;  // no-effect then exogenous: seeds, tried, connected, unconnected, cut
// Operators a block: each block's check reads its operators' facts, so a query touching a
// few operators checks a few dozen, not a page of them.
constexpr std::size_t kOperatorBlock = 16;

// ---------------------------------------------------------------------------------------
// Writing

struct ScalarWriter {
  StringIds& strings;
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

// A column's values as a section checked by blocks.
template <typename T>
void add_column(SectionWriter& w, const char* name, const Column<T>& column,
                std::size_t block_records = 0) {
  const std::span<const T> values = column.span();
  w.add_blocks(name, values.data(), sizeof(T), values.size(), 1, block_records);
}

template <typename T>
void add_column(SectionWriter& w, const char* name, const std::vector<T>& values) {
  w.add_blocks(name, values.data(), sizeof(T), values.size());
}

void write_task(const TaskArrays& a, SectionWriter& w) {
  add_column(w, "variables", a.variables);
  add_column(w, "value_names", a.value_names);
  add_column(w, "operator_heads", a.operator_heads);
  add_column(w, "operators", a.operators, kOperatorBlock);
  add_column(w, "preconditions", a.preconditions);
  add_column(w, "effects", a.effects);
  add_column(w, "conditions", a.conditions);
  add_column(w, "op_static_true", a.op_static_true);
  add_column(w, "op_static_false", a.op_static_false);
  add_column(w, "goal", a.goal);
  add_column(w, "initial_state", a.initial_state);
  add_column(w, "mutex_sizes", a.mutex_sizes);
  add_column(w, "mutex_facts", a.mutex_facts);
  add_column(w, "static_atoms", a.static_atoms);
  add_column(w, "static_false", a.static_false_atoms);
  add_column(w, "static_preds", a.static_predicates);
  add_column(w, "irrelevant", a.irrelevant_atoms);
}

void write_atom_index(const AtomIndex& index, StringIds& strings, SectionWriter& w) {
  auto global = [&](i32 id) { return id < 0 ? id : strings.id(index.strings[id]); };
  std::vector<AtomIndex::Entry> entries;
  for (AtomIndex::Entry e : index.entries.span()) {
    e.key = global(e.key);
    entries.push_back(e);
  }
  auto strings_of = [&](const Column<i32>& ids) {
    std::vector<i32> out;
    for (i32 id : ids.span()) out.push_back(global(id));
    return out;
  };
  add_column(w, "atom_entries", entries);
  add_column(w, "atom_default", index.default_value);
  add_column(w, "atom_var_pred", index.static_var_predicate);
  add_column(w, "atom_var_atom", strings_of(index.static_var_atom));
  add_column(w, "atom_st_text", strings_of(index.static_atom_text));
  add_column(w, "atom_st_index", index.static_atom_index);
  add_column(w, "atom_st_pred", index.static_atom_predicate);
  add_column(w, "atom_predicates", index.predicate_has_atoms);
  add_column(w, "atom_hash", index.table);
}

void write_tree(SectionWriter& w, const MatchTree& tree, const char* nodes, const char* children,
                const char* items) {
  const std::span<const i32> node_ints = tree.nodes().span();
  w.add_blocks(nodes, node_ints.data(), sizeof(i32), node_ints.size(), MatchTree::kNodeInts);
  add_column(w, children, tree.children());
  add_column(w, items, tree.items());
}

}  // namespace

std::string ts_to_binary(const TransitionSystem& ts) {
  ts.check_all();
  SectionWriter w;
  StringIds strings;
  const std::string meta = ts_summary_to_json(ts).dump();  // for people and tools, not mars
  w.add("meta", meta.data(), 1, meta.size());

  const sas::Task& task = ts.task();
  bool use_metric = task.use_metric;
  std::vector<i64> scalars;
  for_each_scalar(ts, use_metric, ScalarWriter{strings, scalars});
  w.add("scalars", scalars);
  for_each_name_list(ts, [&](const char* name, const std::vector<std::string>& names) {
    std::vector<i32> ids;
    for (const std::string& n : names) ids.push_back(strings.id(n));
    w.add(name, ids);
  });
  write_task(flatten_task(task, strings), w);
  const std::uint64_t digest = ts.task_source->digest();
  w.add("task_digest", &digest, sizeof digest, 1);

  w.add("plan", ts.plan.operators);
  StringTable actions;
  for (int i = 0; i < ts.plan_length(); ++i) actions.add(ts.plan_action(i));
  w.add("plan_text_at", actions.offsets());
  w.add("plan_text", actions.chars());
  w.add("plan_states", ts.plan_state_ids);
  w.add("suffix_cost", ts.suffix_cost);
  std::vector<i32> kernel_sizes;
  std::vector<sas::Fact> kernel_facts;
  for (const PartialState& k : ts.kernels) {
    kernel_sizes.push_back(static_cast<i32>(k.size()));
    kernel_facts.insert(kernel_facts.end(), k.begin(), k.end());
  }
  w.add("kernel_sizes", kernel_sizes);
  w.add("kernel_facts", kernel_facts);
  std::vector<i32> steps;
  for (const StepFigures& s : ts.figures.steps)
    for (const SeedCounts* c : {&s.no_effect, &s.exogenous})
      steps.insert(steps.end(), {c->seeds, c->tried, c->connected, c->unconnected, c->cut});
  w.add("figure_steps", steps);
  if (ts.agent_mask.empty()) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(task.num_operators()), 0);
    for (int op : agent_operators(task, ts.options.agent, ts.options.team)) mask[op] = 1;
    add_column(w, "agent_mask", mask);
  } else {
    add_column(w, "agent_mask", ts.agent_mask);
  }
  write_atom_index(ts.atom_index ? *ts.atom_index : *build_atom_index(task), strings, w);
  const MatchTree successors(planner::SuccessorGenerator(task).arrays());
  write_tree(w, successors, "succ_nodes", "succ_children", "succ_operators");
  write_tree(w, ts.recovery_tree ? *ts.recovery_tree : *build_recovery_index(ts), "rec_nodes",
             "rec_children", "rec_states");
  add_column(w, "seed_index",
             ts.seed_index.empty() ? Column<long long>(seed_keys(ts)) : ts.seed_index);
  const TeamArrays team =
      ts.team_arrays ? *ts.team_arrays : team_arrays(make_team(task, ts.options.team));
  add_column(w, "team_owner", team.owner);
  add_column(w, "team_touched_at", team.touched_at);
  add_column(w, "team_touched", team.touched);
  add_column(w, "team_achiev_at", team.achievers_at);
  add_column(w, "team_achievers", team.achievers);

  // T' itself, checked a block at a time when read.
  const auto storage = ts.states->storage();
  w.add_blocks("states", storage.data(), sizeof(planner::PackedWord), storage.size(),
               static_cast<std::size_t>(ts.packer->num_words()));
  const auto table = ts.states->table();
  w.add_blocks("state_table", table.data(), sizeof(planner::StateId), table.size());
  add_column(w, "out_begin", ts.out_begin);
  add_column(w, "edge_to", ts.edge_to);
  add_column(w, "edge_op", ts.edge_op);
  for_each_state_field(ts, [&](const char* name, const auto& column, long long, long long) {
    add_column(w, name, column);
  });

  // The string table last: every name above has its number by now.
  add_column(w, "string_at",
             Column<std::uint64_t>(std::vector<std::uint64_t>(strings.table().offsets().begin(),
                                                              strings.table().offsets().end())));
  add_column(w, "strings",
             Column<char>(std::vector<char>(strings.table().chars().begin(),
                                            strings.table().chars().end())));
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

 private:
  std::unique_ptr<SectionReader> reader_;
};

// Something viewing the mapping, kept alive with it (the aliasing constructor alone would
// own the mapping and leak the part).
template <typename T>
struct WithMapping {
  template <typename... Args>
  explicit WithMapping(std::shared_ptr<const StoredParts> m, Args&&... args)
      : mapping(std::move(m)), part(std::forward<Args>(args)...) {}
  std::shared_ptr<const StoredParts> mapping;
  T part;
};

template <typename T, typename... Args>
std::pair<std::shared_ptr<T>, T*> with_mapping(const std::shared_ptr<const StoredParts>& mapping,
                                               Args&&... args) {
  auto both = std::make_shared<WithMapping<T>>(mapping, std::forward<Args>(args)...);
  T* part = &both->part;
  return {std::shared_ptr<T>(both, part), part};
}

bool in(long long v, long long lo, long long hi) { return v >= lo && v <= hi; }

[[noreturn]] void bad_record(const std::string& path, const char* section, std::size_t record,
                             const std::string& what) {
  throw InputError::in_file(path, fmt::format("section '{}'[{}]: {} (a binary T' from `mars "
                                              "extend`, damaged? extend again)",
                                              section, record, what));
}

// Every value of `values[first, end)` in [lo, hi].
template <typename T>
void check_range(const std::string& path, const char* name, std::span<const T> values,
                 std::size_t first, std::size_t end, long long lo, long long hi) {
  for (std::size_t i = first; i < end; ++i)
    if (static_cast<long long>(values[i]) < lo || static_cast<long long>(values[i]) > hi)
      bad_record(
          path, name, i,
          fmt::format("{} is out of range [{}, {}]", static_cast<long long>(values[i]), lo, hi));
}

// A span [begin, begin + count) inside a section of `size` elements.
bool fits(long long begin, long long count, std::size_t size) {
  return begin >= 0 && count >= 0 && begin + count <= static_cast<long long>(size);
}

// Reads the sections of a binary T' into it: the small ones now, the rest as views whose
// blocks are checked (checksum, then every index they hold) on their first read.
class Loader {
 public:
  Loader(SectionReader& r, TransitionSystem& ts, const std::shared_ptr<const StoredParts>& mapping)
      : r_(r), ts_(ts), mapping_(mapping), path_(&r.path()) {}

  // A section checked by blocks with `values(all, first, end)` after each block's checksum,
  // as a column.
  template <typename T, typename Values>
  void column(Column<T>& into, const char* name, std::uint64_t count, Values values) {
    const auto [span, check] = r_.blocks<T>(name, count, 1, values);
    into.view(span, check);
  }
  template <typename T>
  void column(Column<T>& into, const char* name, std::uint64_t count = kAny) {
    column(into, name, count, [](std::span<const T>, std::size_t, std::size_t) {});
  }
  // Values all in [lo, hi].
  template <typename T>
  void ranged(Column<T>& into, const char* name, std::uint64_t count, long long lo, long long hi) {
    const std::string* path = path_;
    column(into, name, count,
           [path, name, lo, hi](std::span<const T> all, std::size_t first, std::size_t end) {
             check_range(*path, name, all, first, end, lo, hi);
           });
  }

  void strings() {
    const std::uint64_t chars = r_.unchecked<char>("strings", kAny).size();
    const std::string* path = path_;
    const auto [at, at_check] = r_.blocks<std::uint64_t>(
        "string_at", kAny, 1,
        [path, chars](std::span<const std::uint64_t> all, std::size_t first, std::size_t end) {
          for (std::size_t i = first; i < end; ++i) {
            // Against its neighbour as stored: that one's own block is checked before it is used.
            const bool ok = all[i] <= chars && (i == 0 ? all[i] == 0 : all[i] >= all[i - 1]) &&
                            (i + 1 != all.size() || all[i] == chars);
            if (!ok) bad_record(*path, "string_at", i, "does not span the strings in order");
          }
        });
    if (at.empty()) r_.fail("section 'string_at': empty");
    const auto [text, text_check] =
        r_.blocks<char>("strings", kAny, 1, [](std::span<const char>, std::size_t, std::size_t) {});
    strings_.view(at, text, at_check, text_check);
  }

  std::string text(i64 id, const char* where) const {
    if (id < 0 || id >= strings_.size())
      r_.fail(fmt::format("section '{}': string {} out of range", where, id));
    return strings_.text(static_cast<int>(id));
  }

  void scalars() {
    std::size_t count = 0;
    bool use_metric = false;
    for_each_scalar(ts_, use_metric, [&](const char*, auto&) { ++count; });
    const auto values = r_.whole<i64>("scalars", count);
    std::size_t k = 0;
    for_each_scalar(ts_, use_metric,
                    [&](const char* name, auto& field) { read_scalar(name, values[k++], field); });
    use_metric_ = use_metric;
    for_each_name_list(ts_, [&](const char* name, std::vector<std::string>& names) {
      for (i32 id : r_.whole<i32>(name, kAny)) names.push_back(text(id, name));
    });
  }

  // The task, as views into the file (reactive/tprime/task_view.h).
  std::shared_ptr<const TaskSource> task() {
    auto [shared, source] = with_mapping<TaskSource>(mapping_, *path_);
    TaskView& view = source->fill();
    TaskArrays& a = view.fill_arrays();
    view.fill_strings().view_of(strings_);
    a.use_metric = use_metric_;
    const std::string* path = path_;
    const long long strings = strings_.size();
    const long long values = static_cast<long long>(r_.unchecked<i32>("value_names", kAny).size());
    const TaskView* v = &view;

    column(a.variables, "variables", kAny,
           [path, strings, values](std::span<const VariableRecord> all, std::size_t first,
                                   std::size_t end) {
             for (std::size_t i = first; i < end; ++i) {
               const VariableRecord& x = all[i];
               if (!in(x.name, 0, strings - 1) || !in(x.domain, 1, 1 << 30) ||
                   !fits(x.value_begin, x.domain, static_cast<std::size_t>(values)))
                 bad_record(*path, "variables", i, "a name or values out of range");
             }
           });
    const long long vars = static_cast<long long>(a.variables.size());
    // A fact (var, value) of the task.
    auto fact_ok = [v, vars](const sas::Fact& f) {
      return in(f.var, 0, vars - 1) && in(f.value, 0, v->domain_size(f.var) - 1);
    };
    auto sorted_facts = [path, fact_ok](const char* name, std::span<const sas::Fact> all,
                                        std::size_t first, std::size_t end) {
      for (std::size_t i = first; i < end; ++i)
        if (!fact_ok(all[i]) || (i > 0 && all[i].var <= all[i - 1].var))
          bad_record(*path, name, i, "a fact out of range or out of order");
    };
    ranged(a.value_names, "value_names", kAny, 0, strings - 1);
    for (auto [list, name] : {std::pair{&a.static_atoms, "static_atoms"},
                              {&a.static_false_atoms, "static_false"},
                              {&a.static_predicates, "static_preds"},
                              {&a.irrelevant_atoms, "irrelevant"}})
      ranged(*list, name, kAny, 0, strings - 1);
    // The operators' own arrays: their checksums here, what they hold with their operators.
    column(a.preconditions, "preconditions");
    column(a.effects, "effects");
    column(a.conditions, "conditions");
    column(a.op_static_true, "op_static_true");
    column(a.op_static_false, "op_static_false");
    column(a.operator_heads, "operator_heads", kAny,
           [path, strings](std::span<const OperatorHead> all, std::size_t first, std::size_t end) {
             for (std::size_t o = first; o < end; ++o)
               if (!in(all[o].name, 0, strings - 1) || all[o].cost < 0)
                 bad_record(*path, "operator_heads", o, "a name or cost out of range");
           });
    column(
        a.operators, "operators", a.operator_heads.size(),
        [path, fact_ok, a = &a](std::span<const OperatorRecord> all, std::size_t first,
                                std::size_t end) {
          for (std::size_t o = first; o < end; ++o) {
            const OperatorRecord& r = all[o];
            auto bad = [&](const char* what) { bad_record(*path, "operators", o, what); };
            if (!fits(r.pre_begin, r.pre_count, a->preconditions.size()) ||
                !fits(r.eff_begin, r.eff_count, a->effects.size()) ||
                !fits(r.st_begin, r.st_count, a->op_static_true.size()) ||
                !fits(r.sf_begin, r.sf_count, a->op_static_false.size()))
              bad("its preconditions, effects or static atoms lie outside their sections");
            const auto pre = a->preconditions.range(r.pre_begin, r.pre_begin + r.pre_count);
            for (std::size_t k = 0; k < pre.size(); ++k)
              if (!fact_ok(pre[k]) || (k > 0 && pre[k].var <= pre[k - 1].var))
                bad("a precondition out of range or out of order");
            for (const EffectRecord& e : a->effects.range(r.eff_begin, r.eff_begin + r.eff_count)) {
              if (!fact_ok({e.var, e.value}) ||
                  !fits(e.cond_begin, e.cond_count, a->conditions.size()))
                bad("an effect out of range");
              for (const sas::Fact& c :
                   a->conditions.range(e.cond_begin, e.cond_begin + e.cond_count))
                if (!fact_ok(c)) bad("an effect condition out of range");
            }
            for (i32 s : a->op_static_true.range(r.st_begin, r.st_begin + r.st_count))
              if (!in(s, 0, static_cast<long long>(a->static_atoms.size()) - 1))
                bad("a static atom out of range");
            for (i32 s : a->op_static_false.range(r.sf_begin, r.sf_begin + r.sf_count))
              if (!in(s, 0, static_cast<long long>(a->static_false_atoms.size()) - 1))
                bad("a static atom out of range");
          }
        });
    column(a.goal, "goal", kAny,
           [sorted_facts](std::span<const sas::Fact> all, std::size_t first, std::size_t end) {
             sorted_facts("goal", all, first, end);
           });
    column(a.initial_state, "initial_state", static_cast<std::uint64_t>(vars),
           [path, v](std::span<const i32> all, std::size_t first, std::size_t end) {
             for (std::size_t i = first; i < end; ++i)
               if (!in(all[i], 0, v->domain_size(static_cast<int>(i)) - 1))
                 bad_record(*path, "initial_state", i, "not a value of its variable");
           });
    ranged(a.mutex_sizes, "mutex_sizes", kAny, 0, 1 << 30);
    column(a.mutex_facts, "mutex_facts", kAny,
           [path, fact_ok](std::span<const sas::Fact> all, std::size_t first, std::size_t end) {
             for (std::size_t i = first; i < end; ++i)
               if (!fact_ok(all[i])) bad_record(*path, "mutex_facts", i, "a fact out of range");
           });
    source->filled();
    source->set_digest(r_.whole<std::uint64_t>("task_digest", 1)[0]);
    view_ = v;
    domains_.resize(static_cast<std::size_t>(vars));
    for (int var = 0; var < vars; ++var) domains_[var] = view.domain_size(var);
    return shared;
  }

  // Every variable's domain size (the packer needs them all).
  const std::vector<int>& domains() const { return domains_; }

  void plan() {
    const TaskView& task = *view_;
    const long long ops = task.num_operators();
    const auto plan = r_.whole<i32>("plan", kAny);
    for (i32 op : plan)
      if (!in(op, 0, ops - 1)) r_.fail("section 'plan': operator out of range");
    ts_.plan.operators.assign(plan.begin(), plan.end());
    const std::uint64_t n = plan.size();
    const std::uint64_t count = r_.header().num_states;
    // The plan's actions as text: checked whole, one small section, what answers print.
    const auto text_at = r_.whole<std::uint64_t>("plan_text_at", n + 1);
    const auto text = r_.whole<char>("plan_text", kAny);
    for (std::size_t i = 0; i <= n; ++i)
      if ((i == 0 ? text_at[0] != 0 : text_at[i] < text_at[i - 1]) || text_at[i] > text.size() ||
          (i == n && text_at[i] != text.size()))
        r_.fail("section 'plan_text_at': does not span the plan's actions");
    ts_.plan_actions.view(text_at, text);
    const auto plan_states = r_.whole<i32>("plan_states", n + 1);
    for (i32 id : plan_states)
      if (id < 0 || static_cast<std::uint64_t>(id) >= count)
        r_.fail("section 'plan_states': a state id is out of range");
    ts_.plan_state_ids.assign(plan_states.begin(), plan_states.end());
    // Costs are sums, not indices: their section's checksum vouches for them (reading the
    // plan's operators here would check a block of operators per step at every load).
    const auto suffix = r_.whole<i64>("suffix_cost", n + 1);
    for (std::size_t i = 0; i <= n; ++i)
      if ((i < n && suffix[i] < suffix[i + 1]) || suffix[n] != 0)
        r_.fail("section 'suffix_cost': not the costs of the plan's suffixes");
    ts_.suffix_cost.assign(suffix.begin(), suffix.end());
    if (ts_.plan.cost != suffix[0]) r_.fail("section 'scalars': plan_cost is not the plan's cost");

    const auto sizes = r_.whole<i32>("kernel_sizes", n + 1);
    const auto facts = r_.whole<sas::Fact>("kernel_facts", kAny);
    ts_.kernels.resize(n + 1);
    std::size_t at = 0;
    const long long vars = task.num_variables();
    const std::vector<int>& domain = domains_;
    for (std::size_t i = 0; i <= n; ++i) {
      if (!fits(static_cast<long long>(at), sizes[i], facts.size()))
        r_.fail("section 'kernel_facts': shorter than the kernels' sizes say");
      PartialState& kernel = ts_.kernels[i];
      kernel.assign(facts.begin() + static_cast<std::ptrdiff_t>(at),
                    facts.begin() + static_cast<std::ptrdiff_t>(at + sizes[i]));
      at += static_cast<std::size_t>(sizes[i]);
      for (std::size_t k = 0; k < kernel.size(); ++k)
        if (!in(kernel[k].var, 0, vars - 1) || !in(kernel[k].value, 0, domain[kernel[k].var] - 1) ||
            (k > 0 && kernel[k].var <= kernel[k - 1].var))
          r_.fail("section 'kernel_facts': a fact out of range or out of order");
    }
    if (at != facts.size()) r_.fail("section 'kernel_facts': values left over");

    const auto steps = r_.whole<i32>("figure_steps", kAny);
    if (steps.size() % kStepInts != 0 || steps.size() / kStepInts > n)
      r_.fail("section 'figure_steps': not one record per plan step");
    for (std::size_t s = 0; s < steps.size(); s += kStepInts) {
      auto counts = [&](std::size_t k) {
        return SeedCounts{steps[k], steps[k + 1], steps[k + 2], steps[k + 3], steps[k + 4]};
      };
      ts_.figures.steps.push_back({counts(s), counts(s + 5)});
    }
    ranged(ts_.agent_mask, "agent_mask", static_cast<std::uint64_t>(ops), 0, 1);
  }

  // The observation reader's tables, read in place.
  std::shared_ptr<const AtomIndex> atom_index() {
    const TaskView* task = view_;
    auto [shared, index] = with_mapping<AtomIndex>(mapping_);
    index->strings.view_of(strings_);
    const std::string* path = path_;
    const long long strings = strings_.size();
    const long long vars = task->num_variables();
    const long long statics = task->num_static_atoms();
    const long long falses = task->num_static_false_atoms();
    const long long irrelevant = task->num_irrelevant_atoms();
    const long long predicates = task->num_static_predicates();
    column(index->entries, "atom_entries", kAny,
           [=](std::span<const AtomIndex::Entry> all, std::size_t first, std::size_t end) {
             for (std::size_t i = first; i < end; ++i) {
               const AtomIndex::Entry& e = all[i];
               bool ok = in(e.key, 0, strings - 1);
               switch (static_cast<AtomIndex::Kind>(e.kind)) {
                 case AtomIndex::Kind::Value:
                   ok = ok && in(e.a, 0, vars - 1) && in(e.b, 0, task->domain_size(e.a) - 1);
                   break;
                 case AtomIndex::Kind::StaticAtom:
                   ok = ok && in(e.a, 0, statics - 1) && in(e.b, -1, predicates - 1);
                   break;
                 case AtomIndex::Kind::StaticFalse:
                   ok = ok && in(e.a, 0, falses - 1);
                   break;
                 case AtomIndex::Kind::Irrelevant:
                   ok = ok && in(e.a, 0, irrelevant - 1);
                   break;
                 case AtomIndex::Kind::StaticPredicate:
                   ok = ok && in(e.a, 0, predicates - 1);
                   break;
                 default:
                   ok = false;
               }
               if (!ok) bad_record(*path, "atom_entries", i, "an entry out of range");
             }
           });
    const auto per_var = static_cast<std::uint64_t>(vars);
    column(index->default_value, "atom_default", per_var,
           [path, task](std::span<const i32> all, std::size_t first, std::size_t end) {
             for (std::size_t i = first; i < end; ++i)
               if (!in(all[i], -1, task->domain_size(static_cast<int>(i)) - 1))
                 bad_record(*path, "atom_default", i, "not a value of its variable");
           });
    ranged(index->static_var_predicate, "atom_var_pred", per_var, -1, predicates - 1);
    ranged(index->static_var_atom, "atom_var_atom", per_var, -1, strings - 1);
    const auto per_static = static_cast<std::uint64_t>(statics);
    ranged(index->static_atom_text, "atom_st_text", per_static, 0, strings - 1);
    ranged(index->static_atom_index, "atom_st_index", per_static, -1, statics - 1);
    ranged(index->static_atom_predicate, "atom_st_pred", per_static, -1, predicates - 1);
    ranged(index->predicate_has_atoms, "atom_predicates", static_cast<std::uint64_t>(predicates), 0,
           1);
    const std::uint64_t slots = r_.unchecked<i32>("atom_hash", kAny).size();
    if (slots == 0 || (slots & (slots - 1)) != 0 || slots < index->entries.size())
      r_.fail("section 'atom_hash': its size is not a power of two above the entries");
    ranged(index->table, "atom_hash", slots, -1, static_cast<long long>(index->entries.size()) - 1);
    return shared;
  }

  // The successor generator, walked in place (reactive/tprime/match_tree.h).
  std::shared_ptr<const MatchTree> successors() {
    const TaskView* task = view_;
    const long long ops = task->num_operators();
    return match_tree("succ_nodes", "succ_children", "succ_operators", ops);
  }

  // A tree of `items` below `item_count`, each node checked when first read: its variable,
  // its items' range, its children (after it, within the children of its variable's values).
  std::shared_ptr<const MatchTree> match_tree(const char* nodes_name, const char* children_name,
                                              const char* items_name, long long item_count) {
    const TaskView* task = view_;
    const std::string* path = path_;
    Column<i32> nodes, children, items;
    ranged(items, items_name, kAny, 0, item_count - 1);
    column(children, children_name);
    const long long node_ints = static_cast<long long>(r_.unchecked<i32>(nodes_name, kAny).size());
    if (node_ints % MatchTree::kNodeInts != 0)
      r_.fail(fmt::format("section '{}': not whole nodes", nodes_name));
    const long long count = node_ints / MatchTree::kNodeInts;
    const long long vars = task->num_variables();
    const auto item_size = static_cast<long long>(items.size());
    auto [shared, tree] = with_mapping<MatchTree>(mapping_);
    const auto built = tree;  // a lambda cannot capture a structured binding (clang < 16)
    // A node's children are read through the tree's own column (and its block checks).
    // Nodes are records of kNodeInts: checked by blocks of whole nodes.
    const auto [node_span, node_check] = r_.blocks<i32>(
        nodes_name, static_cast<std::uint64_t>(count), MatchTree::kNodeInts,
        [=](std::span<const i32> all, std::size_t first, std::size_t end) {
          for (std::size_t node = first; node < end; ++node) {
            const i32* n = all.data() + node * MatchTree::kNodeInts;
            const long long i = static_cast<long long>(node);
            auto after = [&](long long child) {
              return child == -1 || in(child, i + 1, count - 1);
            };
            bool ok = in(n[0], -1, vars - 1) && n[1] >= 0 && n[1] <= n[2] && n[2] <= item_size;
            if (ok && n[0] >= 0) {
              const long long domain = task->domain_size(n[0]);
              ok = fits(n[3], domain, built->children_size()) && after(n[4]);
              for (long long c = 0; ok && c < domain; ++c)
                ok = after(built->child(static_cast<std::size_t>(n[3] + c)));
            }
            if (!ok) bad_record(*path, nodes_name, node, "a node out of range");
          }
        });
    nodes.view(node_span, node_check);
    *tree = MatchTree(std::move(nodes), std::move(children), std::move(items));
    return shared;
  }

  std::shared_ptr<const TeamArrays> team() {
    const TaskView* task = view_;
    auto [shared, team] = with_mapping<TeamArrays>(mapping_);
    const long long agents = static_cast<long long>(ts_.options.team.size());
    ranged(team->owner, "team_owner", static_cast<std::uint64_t>(task->num_operators()), -1,
           agents - 1);
    ranged(team->touched, "team_touched", kAny, 0, agents - 1);
    ranged(team->achievers, "team_achievers", kAny, 0, agents - 1);
    offsets(team->touched_at, "team_touched_at", static_cast<std::uint64_t>(task->num_variables()),
            team->touched.size());
    offsets(team->achievers_at, "team_achiev_at", task->goal().size(), team->achievers.size());
    return shared;
  }

  // lists + 1 offsets from 0 to `items`, never decreasing.
  void offsets(Column<i64>& into, const char* name, std::uint64_t lists, std::size_t items) {
    const std::string* path = path_;
    column(into, name, lists + 1,
           [path, name, items](std::span<const i64> all, std::size_t first, std::size_t end) {
             for (std::size_t i = first; i < end; ++i) {
               const bool ok = in(all[i], 0, static_cast<long long>(items)) &&
                               (i == 0 ? all[i] == 0 : all[i] >= all[i - 1]) &&
                               (i + 1 != all.size() || all[i] == static_cast<long long>(items));
               if (!ok) bad_record(*path, name, i, "offsets out of order");
             }
           });
  }

  const TaskView& view() const { return *view_; }
  const std::string& path() const { return *path_; }

 private:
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
  std::shared_ptr<const StoredParts> mapping_;
  const std::string* path_;  // the reader's: lives with the mapping
  StringTable strings_;
  bool use_metric_ = false;
  const TaskView* view_ = nullptr;
  std::vector<int> domains_;
};

// The hash table's size: a power of two above the state count (the registry's invariant).
std::uint64_t table_size(const SectionReader& r, std::uint64_t count) {
  const std::uint64_t size = r.unchecked<planner::StateId>("state_table", kAny).size();
  if (size <= count || (size & (size - 1)) != 0)
    r.fail("section 'state_table': its size is not a power of two above the state count");
  return size;
}

}  // namespace

TransitionSystem read_ts_binary(const std::string& path) {
  auto reader = std::make_unique<SectionReader>(path, kTsBinaryVersion);
  SectionReader& r = *reader;
  const SectionFileHeader& header = r.header();
  auto parts = std::make_shared<MappedParts>(std::move(reader));
  TransitionSystem ts;
  ts.stored = parts;

  Loader load(r, ts, parts);
  const std::string* file = &r.path();  // the checks' (not a copy each)
  load.strings();
  load.scalars();
  ts.task_source = load.task();
  load.plan();
  ts.atom_index = load.atom_index();
  ts.successor_tree = load.successors();
  ts.recovery_tree = load.match_tree("rec_nodes", "rec_children", "rec_states",
                                     static_cast<long long>(header.num_states));
  ts.team_arrays = load.team();

  const TaskView& task = load.view();
  {
    const long long keys = static_cast<long long>(ts.plan_length() + 1) * task.num_variables();
    load.column(ts.seed_index, "seed_index", kAny,
                [file, keys](std::span<const long long> all, std::size_t first, std::size_t end) {
                  for (std::size_t i = first; i < end; ++i)
                    if (all[i] < 0 || all[i] >= keys || (i > 0 && all[i] <= all[i - 1]))
                      throw InputError::in_file(*file,
                                                fmt::format("section 'seed_index'[{}]: out of "
                                                            "range or out of order (damaged? "
                                                            "extend again)",
                                                            i));
                });
  }
  const std::vector<int>& sizes = load.domains();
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
      [file, packer, partial, sizes, words](std::span<const planner::PackedWord> all,
                                            std::size_t first, std::size_t end) {
        for (std::size_t s = first; s < end; ++s)
          for (int v : partial)
            if (packer->get(all.data() + s * words, v) >= sizes[v])
              throw InputError::in_file(
                  *file, fmt::format("section 'states': state {} has value {} for variable {} of "
                                     "{} values (a binary T' from `mars extend`, damaged? extend "
                                     "again)",
                                     s, packer->get(all.data() + s * words, v), v, sizes[v]));
      });
  const long long last_id = static_cast<long long>(count) - 1;
  const auto table = r.blocks<planner::StateId>(
      "state_table", table_size(r, count), 1,
      [file, last_id](std::span<const planner::StateId> all, std::size_t first, std::size_t end) {
        check_range(*file, "state_table", all, first, end, -1, last_id);
      });
  ts.states = std::make_unique<planner::StateRegistry>(*ts.packer, states.first, table.first);
  ts.state_check = states.second;
  ts.table_check = table.second;

  const long long edges = static_cast<long long>(header.num_transitions);
  const long long ops = task.num_operators();
  load.column(ts.out_begin, "out_begin", count + 1,
              [file, edges](std::span<const long long> all, std::size_t first, std::size_t end) {
                check_range(*file, "out_begin", all, first, end, 0, edges);
                for (std::size_t s = first + 1; s < end; ++s)
                  if (all[s] < all[s - 1])
                    throw InputError::in_file(*file,
                                              "section 'out_begin': not increasing (a binary T' "
                                              "from `mars extend`, damaged? extend again)");
                if ((first == 0 && all[0] != 0) || (end == all.size() && all[end - 1] != edges))
                  throw InputError::in_file(*file,
                                            "section 'out_begin': does not span the transitions");
              });
  load.ranged(ts.edge_to, "edge_to", static_cast<std::uint64_t>(edges), 0, last_id);
  load.ranged(ts.edge_op, "edge_op", static_cast<std::uint64_t>(edges), 0, ops - 1);
  for_each_state_field(ts, [&](const char* name, auto& column, long long lo, long long hi) {
    load.ranged(column, name, count, lo, hi);
  });
  return ts;
}

}  // namespace mars::reactive
