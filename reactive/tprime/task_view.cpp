#include "reactive/tprime/task_view.h"

#include "core/error.h"
#include "core/hash.h"
#include "planner/plan.h"

namespace mars::reactive {

TaskView::TaskView(TaskArrays arrays, StringTable strings)
    : a_(std::move(arrays)), strings_(std::move(strings)) {
  cache_spans();
}

void TaskView::cache_spans() {
  pre_ = a_.preconditions.span_unchecked();
  eff_ = a_.effects.span_unchecked();
  cond_ = a_.conditions.span_unchecked();
  st_ = a_.op_static_true.span_unchecked();
  sf_ = a_.op_static_false.span_unchecked();
}

void TaskView::check_all() const {
  a_.variables.span();
  a_.value_names.span();
  a_.operator_heads.span();
  a_.operators.span();
  for (const auto* facts : {&a_.preconditions, &a_.conditions, &a_.goal, &a_.mutex_facts})
    facts->span();
  a_.effects.span();
  for (const auto* ints :
       {&a_.op_static_true, &a_.op_static_false, &a_.initial_state, &a_.mutex_sizes,
        &a_.static_atoms, &a_.static_false_atoms, &a_.static_predicates, &a_.irrelevant_atoms})
    ints->span();
  strings_.offsets();
  strings_.chars();
}

bool is_applicable(const TaskView& task, std::span<const int> state, int op) {
  for (const sas::Fact& pre : task.preconditions(op))
    if (state[pre.var] != pre.value) return false;
  return true;
}

void apply(const TaskView& task, std::span<const int> state, int op, std::vector<int>& next) {
  next.assign(state.begin(), state.end());
  for (const EffectRecord& effect : task.effects(op)) {
    bool fires = true;
    for (const sas::Fact& cond : task.conditions(effect))
      if (state[cond.var] != cond.value) fires = false;
    if (fires) next[effect.var] = effect.value;
  }
}

std::vector<int> successor(const TaskView& task, const std::vector<int>& state, int op) {
  std::vector<int> next;
  apply(task, state, op, next);
  return next;
}

std::string pddl_action(const TaskView& task, int op) {
  return planner::pddl_action(std::string(task.operator_name(op)));
}

std::string value_atom(const TaskView& task, int var, int value) {
  return sas::value_name_to_pddl(std::string(task.value_name(var, value)));
}

std::uint64_t task_digest(const TaskView& task) {
  Hasher h(static_cast<std::uint64_t>(task.num_variables()));
  auto add = [&](std::string_view text) {
    h.add(text.size());
    for (char c : text) h.add(static_cast<unsigned char>(c));
  };
  for (int v = 0; v < task.num_variables(); ++v)
    for (int d = 0; d < task.domain_size(v); ++d) add(task.value_name(v, d));
  h.add(static_cast<std::uint64_t>(task.num_operators()));
  for (int op = 0; op < task.num_operators(); ++op) add(task.operator_name(op));
  return h.finish();
}

std::uint64_t TaskSource::digest() const {
  std::call_once(digest_made_,
                 [&] { digest_ = stored_digest_ ? *stored_digest_ : task_digest(view()); });
  return digest_;
}

TaskArrays flatten_task(const sas::Task& task, StringIds& strings) {
  std::vector<VariableRecord> variables;
  std::vector<std::int32_t> value_names;
  for (const sas::Variable& v : task.variables) {
    variables.push_back({strings.id(v.name), v.axiom_layer, v.domain_size(),
                         static_cast<std::int32_t>(value_names.size())});
    for (const std::string& name : v.values) value_names.push_back(strings.id(name));
  }
  std::vector<OperatorHead> heads;
  std::vector<OperatorRecord> operators;
  std::vector<sas::Fact> pre, conditions;
  std::vector<EffectRecord> effects;
  std::vector<std::int32_t> static_true, static_false;
  auto size = [](const auto& v) { return static_cast<std::int32_t>(v.size()); };
  for (const sas::Operator& op : task.operators) {
    heads.push_back({strings.id(op.name), op.cost});
    operators.push_back({size(pre), size(op.preconditions), size(effects), size(op.effects),
                         size(static_true), size(op.static_true), size(static_false),
                         size(op.static_false)});
    pre.insert(pre.end(), op.preconditions.begin(), op.preconditions.end());
    for (const sas::Effect& e : op.effects) {
      effects.push_back({e.var, e.value, size(conditions), size(e.conditions)});
      conditions.insert(conditions.end(), e.conditions.begin(), e.conditions.end());
    }
    static_true.insert(static_true.end(), op.static_true.begin(), op.static_true.end());
    static_false.insert(static_false.end(), op.static_false.begin(), op.static_false.end());
  }
  std::vector<std::int32_t> mutex_sizes;
  std::vector<sas::Fact> mutex_facts;
  for (const sas::MutexGroup& g : task.mutex_groups) {
    mutex_sizes.push_back(size(g.facts));
    mutex_facts.insert(mutex_facts.end(), g.facts.begin(), g.facts.end());
  }
  auto names = [&](const std::vector<std::string>& list) {
    std::vector<std::int32_t> ids;
    for (const std::string& s : list) ids.push_back(strings.id(s));
    return Column<std::int32_t>(std::move(ids));
  };
  TaskArrays a;
  a.use_metric = task.use_metric;
  a.variables.assign(std::move(variables));
  a.value_names.assign(std::move(value_names));
  a.operator_heads.assign(std::move(heads));
  a.operators.assign(std::move(operators));
  a.preconditions.assign(std::move(pre));
  a.effects.assign(std::move(effects));
  a.conditions.assign(std::move(conditions));
  a.op_static_true.assign(std::move(static_true));
  a.op_static_false.assign(std::move(static_false));
  a.goal.assign(task.goal);
  a.initial_state.assign(task.initial_state);
  a.mutex_sizes.assign(std::move(mutex_sizes));
  a.mutex_facts.assign(std::move(mutex_facts));
  a.static_atoms = names(task.static_atoms);
  a.static_false_atoms = names(task.static_false_atoms);
  a.static_predicates = names(task.static_predicates);
  a.irrelevant_atoms = names(task.irrelevant_atoms);
  return a;
}

sas::Task materialize_task(const TaskView& view, const std::string& file) {
  view.check_all();
  sas::Task task;
  task.use_metric = view.use_metric();
  task.variables.resize(view.num_variables());
  for (int v = 0; v < view.num_variables(); ++v) {
    sas::Variable& var = task.variables[v];
    var.name = view.variable_name(v);
    var.axiom_layer = view.variable(v).axiom_layer;
    for (int d = 0; d < view.domain_size(v); ++d) var.values.emplace_back(view.value_name(v, d));
  }
  task.operators.resize(view.num_operators());
  for (int o = 0; o < view.num_operators(); ++o) {
    sas::Operator& op = task.operators[o];
    op.name = view.operator_name(o);
    op.cost = view.cost(o);
    const auto pre = view.preconditions(o);
    op.preconditions.assign(pre.begin(), pre.end());
    for (const EffectRecord& e : view.effects(o)) {
      const auto cond = view.conditions(e);
      op.effects.push_back({{cond.begin(), cond.end()}, e.var, e.value});
    }
    const auto st = view.static_true(o);
    const auto sf = view.static_false(o);
    op.static_true.assign(st.begin(), st.end());
    op.static_false.assign(sf.begin(), sf.end());
  }
  const std::span<const sas::Fact> mutex_facts = view.arrays().mutex_facts.span();
  std::size_t at = 0;
  for (std::int32_t size : view.arrays().mutex_sizes.span()) {
    if (size < 0 || static_cast<std::size_t>(size) > mutex_facts.size() - at)
      throw InputError::in_file(file, "the task's mutex groups do not fit their facts");
    task.mutex_groups.push_back({{mutex_facts.begin() + static_cast<std::ptrdiff_t>(at),
                                  mutex_facts.begin() + static_cast<std::ptrdiff_t>(at + size)}});
    at += static_cast<std::size_t>(size);
  }
  if (at != mutex_facts.size())
    throw InputError::in_file(file, "the task's mutex groups leave facts over");
  const auto init = view.initial_state();
  task.initial_state.assign(init.begin(), init.end());
  const auto goal = view.goal();
  task.goal.assign(goal.begin(), goal.end());
  auto names = [&](int count, auto at_index) {
    std::vector<std::string> out;
    for (int i = 0; i < count; ++i) out.emplace_back(at_index(i));
    return out;
  };
  task.static_atoms = names(view.num_static_atoms(), [&](int i) { return view.static_atom(i); });
  task.static_false_atoms =
      names(view.num_static_false_atoms(), [&](int i) { return view.static_false_atom(i); });
  task.static_predicates =
      names(view.num_static_predicates(), [&](int i) { return view.static_predicate(i); });
  task.irrelevant_atoms =
      names(view.num_irrelevant_atoms(), [&](int i) { return view.irrelevant_atom(i); });
  return task;
}

TaskSource::TaskSource(sas::Task task)
    : task_(std::make_shared<const sas::Task>(std::move(task))) {}

TaskSource::TaskSource(std::shared_ptr<const sas::Task> task) : task_(std::move(task)) {}

TaskSource::TaskSource(std::string file) : mapped_(true), file_(std::move(file)) {}

const sas::Task& TaskSource::task() const {
  if (mapped_)
    std::call_once(task_made_, [&] {
      task_ = std::make_shared<const sas::Task>(materialize_task(view_, file_));
    });
  return *task_;
}

const TaskView& TaskSource::view() const {
  if (!mapped_)
    std::call_once(view_made_, [&] {
      StringIds strings;
      TaskArrays arrays = flatten_task(*task_, strings);
      view_ = TaskView(std::move(arrays), strings.take());
    });
  return view_;
}

}  // namespace mars::reactive
