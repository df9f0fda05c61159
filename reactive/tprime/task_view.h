// The task of a T' as flat arrays (variables, values, operators with their preconditions,
// effects and conditions, the goal, the names as numbers into one string table): the form
// the binary T' stores it in, read where it lies in the mapped file, or built once from a
// sas::Task for a T' in memory. The queries (applicability, successors, the relaxation,
// the names in answers) read it directly, so opening a T' builds nothing per variable or
// per operator; a sas::Task is made from it only for what needs one (replanning, a .sas).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "reactive/tprime/column.h"
#include "reactive/tprime/string_table.h"
#include "sas/task.h"

namespace mars::reactive {

struct VariableRecord {
  std::int32_t name;  // a string
  std::int32_t axiom_layer;
  std::int32_t domain;       // its values
  std::int32_t value_begin;  // its first value in value_names: also its first proposition
};

// An operator's name and cost (what answers read), apart from where its facts lie (what
// searches read), so that naming a plan's actions checks no facts.
struct OperatorHead {
  std::int32_t name;  // a string
  std::int32_t cost;
};

struct OperatorRecord {
  std::int32_t pre_begin, pre_count;  // in preconditions
  std::int32_t eff_begin, eff_count;  // in effects
  std::int32_t st_begin, st_count;    // in op_static_true
  std::int32_t sf_begin, sf_count;    // in op_static_false
};

// var := value when every fact of conditions [cond_begin, cond_begin + cond_count) holds.
struct EffectRecord {
  std::int32_t var, value;
  std::int32_t cond_begin, cond_count;
};

static_assert(sizeof(sas::Fact) == 2 * sizeof(std::int32_t) && sizeof(VariableRecord) == 16 &&
              sizeof(OperatorHead) == 8 && sizeof(OperatorRecord) == 32 &&
              sizeof(EffectRecord) == 16);

// The arrays: owned (built from a sas::Task) or views into a mapped file, each view with the
// check its file runs on a block's first read. The check of a block of operators covers
// everything they hold (preconditions, effects, conditions, static atoms: indices in range,
// facts within their variables' domains, preconditions sorted by variable), so whatever is
// read through TaskView has been checked.
struct TaskArrays {
  bool use_metric = false;
  Column<VariableRecord> variables;
  Column<std::int32_t> value_names;  // strings, variable after variable
  Column<OperatorHead> operator_heads;
  Column<OperatorRecord> operators;
  Column<sas::Fact> preconditions;
  Column<EffectRecord> effects;
  Column<sas::Fact> conditions;
  Column<std::int32_t> op_static_true;   // into static_atoms
  Column<std::int32_t> op_static_false;  // into static_false_atoms
  Column<sas::Fact> goal;
  Column<std::int32_t> initial_state;
  Column<std::int32_t> mutex_sizes;
  Column<sas::Fact> mutex_facts;
  // Strings: the task's static_atoms, static_false_atoms, static_predicates, irrelevant_atoms.
  Column<std::int32_t> static_atoms, static_false_atoms, static_predicates, irrelevant_atoms;
};

class TaskView {
 public:
  TaskView() = default;
  TaskView(TaskArrays arrays, StringTable strings);

  bool use_metric() const { return a_.use_metric; }
  int num_variables() const { return static_cast<int>(a_.variables.size()); }
  const VariableRecord& variable(int var) const { return a_.variables[var]; }
  int domain_size(int var) const { return variable(var).domain; }
  std::string_view variable_name(int var) const { return strings_[variable(var).name]; }
  std::string_view value_name(int var, int value) const {
    return strings_[a_.value_names[variable(var).value_begin + value]];
  }
  // Values of all variables together: (var, value) is proposition first_value(var) + value.
  int num_values() const { return static_cast<int>(a_.value_names.size()); }
  int first_value(int var) const { return variable(var).value_begin; }

  int num_operators() const { return static_cast<int>(a_.operators.size()); }
  const OperatorRecord& op(int op) const { return a_.operators[op]; }
  int cost(int o) const { return a_.operator_heads[o].cost; }
  std::string_view operator_name(int o) const { return strings_[a_.operator_heads[o].name]; }
  std::span<const sas::Fact> preconditions(int o) const {
    const OperatorRecord& r = op(o);
    return pre_.subspan(r.pre_begin, r.pre_count);
  }
  std::span<const EffectRecord> effects(int o) const {
    const OperatorRecord& r = op(o);
    return eff_.subspan(r.eff_begin, r.eff_count);
  }
  // Of an effect read through effects(): checked with its operator.
  std::span<const sas::Fact> conditions(const EffectRecord& e) const {
    return cond_.subspan(e.cond_begin, e.cond_count);
  }
  std::span<const std::int32_t> static_true(int o) const {
    const OperatorRecord& r = op(o);
    return st_.subspan(r.st_begin, r.st_count);
  }
  std::span<const std::int32_t> static_false(int o) const {
    const OperatorRecord& r = op(o);
    return sf_.subspan(r.sf_begin, r.sf_count);
  }

  std::span<const sas::Fact> goal() const { return a_.goal.span(); }
  std::span<const std::int32_t> initial_state() const { return a_.initial_state.span(); }

  int num_static_atoms() const { return static_cast<int>(a_.static_atoms.size()); }
  std::string_view static_atom(int i) const { return strings_[a_.static_atoms[i]]; }
  int num_static_false_atoms() const { return static_cast<int>(a_.static_false_atoms.size()); }
  std::string_view static_false_atom(int i) const { return strings_[a_.static_false_atoms[i]]; }
  int num_static_predicates() const { return static_cast<int>(a_.static_predicates.size()); }
  std::string_view static_predicate(int i) const { return strings_[a_.static_predicates[i]]; }
  int num_irrelevant_atoms() const { return static_cast<int>(a_.irrelevant_atoms.size()); }
  std::string_view irrelevant_atom(int i) const { return strings_[a_.irrelevant_atoms[i]]; }

  const StringTable& strings() const { return strings_; }
  const TaskArrays& arrays() const { return a_; }
  // For a reader filling a view in place (TaskSource::fill).
  TaskArrays& fill_arrays() { return a_; }
  StringTable& fill_strings() { return strings_; }
  // Reads every block now (a writer, or a test of a damaged file).
  void check_all() const;

 private:
  friend class TaskSource;
  void cache_spans();

  TaskArrays a_;
  StringTable strings_;
  // The arrays an operator record points into (checked with their operators).
  std::span<const sas::Fact> pre_;
  std::span<const EffectRecord> eff_;
  std::span<const sas::Fact> cond_;
  std::span<const std::int32_t> st_, sf_;
};

// planner/plan.h's applicability and successor, on the flat arrays.
bool is_applicable(const TaskView& task, std::span<const int> state, int op);
void apply(const TaskView& task, std::span<const int> state, int op, std::vector<int>& next);
std::vector<int> successor(const TaskView& task, const std::vector<int>& state, int op);
// "(navigate rover-a w1 w2)" (planner::pddl_action of the operator's name).
std::string pddl_action(const TaskView& task, int op);
// "(at rover-a w1)" (sas::value_name_to_pddl of the value's name).
std::string value_atom(const TaskView& task, int var, int value);

// A fingerprint of the task's names (every value's, every operator's, in order): two T's
// whose tasks have the same one were built on one task (a team's T's, for `mars assist`).
std::uint64_t task_digest(const TaskView& task);

// The arrays of `task`, its names numbered by `strings` (shared with the rest of a file).
TaskArrays flatten_task(const sas::Task& task, StringIds& strings);
// The task as a sas::Task again, every block read (and checked) on the way; `file` names
// where it lies in messages.
sas::Task materialize_task(const TaskView& view, const std::string& file);

// The task of a T': built in memory (the view made from it on first use), or a view into a
// mapped file (the sas::Task made from it on first use, for what needs one). Either is
// safe to read from several threads.
class TaskSource {
 public:
  explicit TaskSource(sas::Task task);
  // A task kept elsewhere (it must outlive the source).
  explicit TaskSource(std::shared_ptr<const sas::Task> task);
  // A view of the task in `file`, filled in place (its checks may point into it): fill(),
  // then filled(), before it is shared.
  explicit TaskSource(std::string file);
  TaskView& fill() { return view_; }
  void filled() { view_.cache_spans(); }

  const sas::Task& task() const;
  const TaskView& view() const;
  bool mapped() const { return mapped_; }
  // Whether task() has been made from a mapped view (what queries are meant not to need).
  bool materialized() const { return mapped_ && task_ != nullptr; }
  // task_digest of the view: as the file stores it (set by its reader), or computed once.
  std::uint64_t digest() const;
  void set_digest(std::uint64_t digest) { stored_digest_ = digest; }

 private:
  bool mapped_ = false;
  std::string file_;
  mutable std::once_flag task_made_, view_made_, digest_made_;
  std::optional<std::uint64_t> stored_digest_;
  mutable std::uint64_t digest_ = 0;
  mutable std::shared_ptr<const sas::Task> task_;
  mutable TaskView view_;
};

}  // namespace mars::reactive
