#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

void init_states(TransitionSystem& ts) {
  std::vector<int> sizes;
  for (const sas::Variable& v : ts.task.variables) sizes.push_back(v.domain_size());
  ts.packer = std::make_unique<planner::IntPacker>(sizes);
  ts.states = std::make_unique<planner::StateRegistry>(*ts.packer);
}

std::vector<int> TransitionSystem::state(int id) const {
  std::vector<int> values;
  state(id, values);
  return values;
}

void TransitionSystem::state(int id, std::vector<int>& values) const {
  values.resize(task.num_variables());
  packer->unpack(states->get(id), values);
}

int TransitionSystem::find(std::span<const int> values) const {
  thread_local std::vector<planner::PackedWord> buffer;
  thread_local std::vector<int> copy;
  buffer.assign(packer->num_words(), 0);
  copy.assign(values.begin(), values.end());
  packer->pack(copy, buffer.data());
  return states->find(buffer.data());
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
