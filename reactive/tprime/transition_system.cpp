#include "reactive/tprime/transition_system.h"

#include <algorithm>

#include "core/hash.h"

namespace mars::reactive {

void init_states(TransitionSystem& ts) {
  std::vector<int> sizes;
  const TaskView& task = ts.view();
  for (int v = 0; v < task.num_variables(); ++v) sizes.push_back(task.domain_size(v));
  ts.packer = std::make_unique<planner::IntPacker>(sizes);
  ts.states = std::make_unique<planner::StateRegistry>(*ts.packer);
}

std::vector<int> TransitionSystem::state(int id) const {
  std::vector<int> values;
  state(id, values);
  return values;
}

void TransitionSystem::state(int id, std::vector<int>& values) const {
  if (state_check != nullptr) state_check->touch(static_cast<std::size_t>(id));
  values.resize(static_cast<std::size_t>(packer->num_variables()));
  packer->unpack(states->get(id), values);
}

int TransitionSystem::find(std::span<const int> values) const {
  thread_local std::vector<planner::PackedWord> buffer;
  thread_local std::vector<int> copy;
  buffer.assign(packer->num_words(), 0);
  copy.assign(values.begin(), values.end());
  packer->pack(copy, buffer.data());
  return find_packed(buffer.data());
}

int TransitionSystem::find_packed(const planner::PackedWord* packed) const {
  if (table_check == nullptr) return states->find(packed);
  // The registry's own lookup (planner/state_registry.cpp: the hash of core/hash.h over the
  // packed words, linear probing; the binary T' stores its table as is), over the mapped
  // arrays, each block checked before it is read.
  const std::span<const planner::StateId> table = states->table();
  const std::size_t words = static_cast<std::size_t>(packer->num_words());
  const std::size_t mask = table.size() - 1;
  Hasher h;
  h.add_all(std::span<const planner::PackedWord>(packed, words));
  std::size_t slot = h.finish() & mask;
  for (std::size_t probes = 0; probes <= mask; ++probes) {
    table_check->touch(slot);
    const planner::StateId id = table[slot];
    if (id < 0) return -1;
    state_check->touch(static_cast<std::size_t>(id));
    const planner::PackedWord* stored_state = states->get(id);
    if (std::equal(stored_state, stored_state + words, packed)) return id;
    slot = (slot + 1) & mask;
  }
  return -1;
}

void TransitionSystem::check_all() const {
  if (task_source->mapped()) view().check_all();
  if (atom_index) atom_index->check_all();
  if (successor_tree) successor_tree->check_all();
  if (recovery_tree) recovery_tree->check_all();
  if (team_arrays) team_arrays->check_all();
  agent_mask.span();
  seed_index.span();
  if (state_check != nullptr) state_check->touch_all();
  if (table_check != nullptr) table_check->touch_all();
  for_each_state_field(
      *this, [](const char*, const auto& column, long long, long long) { column.span(); });
  out_begin.span();
  edge_to.span();
  edge_op.span();
}

std::string TransitionSystem::plan_action(int step) const {
  if (plan_actions.size() > step) return plan_actions.text(step);
  return pddl_action(view(), plan.operators[step]);
}

std::size_t TransitionSystem::bytes_per_state() const {
  std::size_t bytes = packer->num_words() * sizeof(planner::PackedWord);
  for_each_state_field(*this, [&](const char*, const auto& column, long long, long long) {
    bytes += sizeof(typename std::decay_t<decltype(column)>::value_type);
  });
  return bytes;
}

void set_transitions(TransitionSystem& ts, const std::vector<Transition>& transitions) {
  const int count = ts.num_states();
  std::vector<long long> begin(count + 1, 0);
  for (const Transition& t : transitions) ++begin[t.from + 1];
  for (int s = 0; s < count; ++s) begin[s + 1] += begin[s];
  std::vector<int> to(transitions.size()), op(transitions.size());
  std::vector<long long> fill(begin.begin(), begin.end() - 1);
  for (const Transition& t : transitions) {
    const long long k = fill[t.from]++;
    to[k] = t.to;
    op[k] = t.op;
  }
  ts.out_begin.assign(std::move(begin));
  ts.edge_to.assign(std::move(to));
  ts.edge_op.assign(std::move(op));
}

}  // namespace mars::reactive
