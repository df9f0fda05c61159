#include "planner/temporal/snap_search.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "planner/int_packer.h"
#include "planner/open_list.h"
#include "planner/successor_generator.h"
#include "planner/temporal/makespan_bound.h"
#include "planner/temporal/partial_plan.h"
#include "planner/temporal/temporal_state_registry.h"

namespace mars::planner::temporal {
namespace {

std::vector<int> domain_sizes(const sas::Task& task) {
  std::vector<int> sizes;
  for (const sas::Variable& v : task.variables) sizes.push_back(v.domain_size());
  return sizes;
}

// The search itself; snap_search() runs it once.
class SnapSearch {
 public:
  SnapSearch(const SnapActions& snaps, TemporalHeuristic& heuristic, ResourceLimits& limits,
             const SnapSearchOptions& options)
      : snaps_(snaps),
        task_(snaps.task()),
        heuristic_(heuristic),
        limits_(limits),
        options_(options),
        packer_(domain_sizes(task_)),
        registry_(packer_),
        generator_(task_),
        partial_(snaps, options.epsilon, options.owner),
        packed_(packer_.num_words()) {}

  SnapSearchResult run();

 private:
  struct Node {
    int parent;  // node
    int op;      // a start (compressed: with its end at once), an end, an instantaneous action
    int depth;
    int steps;  // happenings in the partial plan of the path to it
    int state;  // in the registry
  };
  struct Entry {
    int parent;
    int op;
  };
  class Queue {
   public:
    bool empty() const { return by_h_.empty() && by_f_.empty(); }
    // tie: the second key (a partial plan's makespan in epsilons), or -1 for FIFO ties.
    void push(int weight, int g, int h, int tie, const Entry& e) {
      if (weight == 0 && tie < 0)
        by_h_.push(h, e);
      else if (weight == 0)
        by_f_.push(h, tie, e);
      else
        by_f_.push(static_cast<long long>(g) + static_cast<long long>(weight) * h, h, e);
    }
    Entry pop() { return by_f_.empty() ? by_h_.pop() : by_f_.pop(); }

   private:
    BucketOpenList<Entry> by_h_;
    HeapOpenList<Entry> by_f_;
  };

  // values_ and running_ := the state of node `id`.
  void load(int id);
  // Appends the happenings of `op` to the partial plan (compressed: a start and its end).
  bool append_ops(int op);
  // The state after `op` in values_/running_ into next_values_/next_running_; false when it
  // leaves a running action's invariant broken (or `op` does not fit the running set).
  bool successor(int op);
  // The partial plan := the path to `id`.
  void sync_to(int id);
  bool is_goal() const;
  // h of the state in values_ / running_, whose partial plan is partial_ (with a time-aware
  // heuristic, after relaxed_lower_bound() computed lower_bound_ for it).
  int evaluate();
  // The relaxed lower bound of the partial plan with next_values_ / next_running_ as state.
  double relaxed_lower_bound();
  void expand(int id, int h);
  std::vector<int> path_to(int id) const;

  const SnapActions& snaps_;
  const sas::Task& task_;
  TemporalHeuristic& heuristic_;
  ResourceLimits& limits_;
  SnapSearchOptions options_;
  IntPacker packer_;
  TemporalStateRegistry registry_;
  SuccessorGenerator generator_;
  PartialPlan partial_;
  std::vector<int> path_nodes_;  // the node of each prefix of partial_ (index = depth)
  std::vector<Node> nodes_;
  std::vector<double> best_time_;  // per state: the shortest partial plan that reached it
  Queue queues_[2];                // all successors, preferred successors
  long long turns_[2] = {0, 0};
  std::vector<PackedWord> packed_;
  int loaded_ = -1;
  std::vector<int> values_, running_, next_values_, next_running_, applicable_, after_start_;
  std::vector<char> preferred_flags_;
  std::optional<MakespanBound> relaxed_bound_;
  std::vector<int> time_preferred_;  // the temporal relaxed plan's, with time_aware_heuristic
  std::vector<double> available_;
  std::vector<std::pair<int, double>> running_since_;
  SnapSearchResult result_;
  int best_h_ = TemporalHeuristic::kDeadEnd;
  double lower_bound_ = 0;
  bool pruned_ = false;  // anything pruned by the network or the bound: exhaustion proves nothing
};

void SnapSearch::load(int id) {
  if (loaded_ == id) return;
  registry_.unpack(nodes_[id].state, values_, running_);
  loaded_ = id;
}

bool SnapSearch::append_ops(int op) {
  if (!partial_.append(op)) return false;
  if (!options_.compressed || snaps_.kind(op) != SnapKind::Start) return true;
  if (partial_.append(snaps_.action(snaps_.action_of(op)).end_operator)) return true;
  partial_.truncate(partial_.size() - 1);
  return false;
}

bool SnapSearch::successor(int op) {
  const int action = snaps_.action_of(op);
  const SnapKind kind = snaps_.kind(op);
  const bool runs = action >= 0 && std::binary_search(running_.begin(), running_.end(), action);
  if (kind == SnapKind::End && !runs) return false;
  if (kind == SnapKind::Start && runs) return false;
  if (options_.compressed && kind == SnapKind::End) return false;
  if (options_.owner != nullptr && kind != SnapKind::End && (*options_.owner)[op] >= 0) {
    const int agent = (*options_.owner)[op];
    for (const int a : running_)
      if ((*options_.owner)[snaps_.action(a).start_operator] == agent) return false;  // busy
  }
  next_values_ = values_;
  for (const sas::Effect& e : task_.operators[op].effects) {
    bool fires = true;
    for (const sas::Fact& c : e.conditions)
      if (values_[c.var] != c.value) fires = false;
    if (fires) next_values_[e.var] = e.value;
  }
  next_running_ = running_;
  if (kind == SnapKind::Start)
    next_running_.insert(std::lower_bound(next_running_.begin(), next_running_.end(), action),
                         action);
  else if (kind == SnapKind::End)
    next_running_.erase(std::lower_bound(next_running_.begin(), next_running_.end(), action));
  for (const int a : next_running_)
    if (!snaps_.invariant_holds(a, next_values_)) return false;
  if (!options_.compressed || kind != SnapKind::Start) return true;
  // Compressed: the end at once, from the state after the start.
  const int end = snaps_.action(action).end_operator;
  for (const sas::Fact& f : task_.operators[end].preconditions)
    if (next_values_[f.var] != f.value) return false;
  after_start_ = next_values_;
  for (const sas::Effect& e : task_.operators[end].effects) {
    bool fires = true;
    for (const sas::Fact& c : e.conditions)
      if (after_start_[c.var] != c.value) fires = false;
    if (fires) next_values_[e.var] = e.value;
  }
  next_running_ = running_;
  for (const int a : next_running_)
    if (!snaps_.invariant_holds(a, next_values_)) return false;
  return true;
}

void SnapSearch::sync_to(int id) {
  std::vector<int> chain;  // nodes below the common prefix, deepest first
  int k = id;
  while (k >= 0) {
    const int depth = nodes_[k].depth;
    if (depth < static_cast<int>(path_nodes_.size()) && path_nodes_[depth] == k) break;
    chain.push_back(k);
    k = nodes_[k].parent;
  }
  path_nodes_.resize(nodes_[k].depth + 1);  // the root is always on the path
  partial_.truncate(nodes_[k].steps);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    if (!append_ops(nodes_[*it].op))
      throw InternalError("temporal search: a partial plan once consistent is not any more");
    path_nodes_.push_back(*it);
  }
}

double SnapSearch::relaxed_lower_bound() {
  partial_.availability(available_, running_since_);
  return relaxed_bound_->evaluate(next_values_, available_, running_since_);
}

int SnapSearch::evaluate() {
  if (!options_.time_aware_heuristic) return heuristic_.evaluate(values_, running_);
  if (partial_.size() == 0) lower_bound_ = relaxed_lower_bound();  // the root
  if (lower_bound_ == MakespanBound::kUnreachable) return TemporalHeuristic::kDeadEnd;
  return relaxed_bound_->relaxed_plan(time_preferred_);
}

bool SnapSearch::is_goal() const {
  if (!running_.empty()) return false;
  for (const sas::Fact& g : task_.goal)
    if (values_[g.var] != g.value) return false;
  return true;
}

std::vector<int> SnapSearch::path_to(int id) const {
  std::vector<int> ops;
  for (int k = id; nodes_[k].parent >= 0; k = nodes_[k].parent) {
    const int op = nodes_[k].op;
    if (options_.compressed && snaps_.kind(op) == SnapKind::Start)
      ops.push_back(snaps_.action(snaps_.action_of(op)).end_operator);
    ops.push_back(op);
  }
  std::reverse(ops.begin(), ops.end());
  return ops;
}

void SnapSearch::expand(int id, int h) {
  ++result_.expanded;
  load(id);
  applicable_.clear();
  generator_.applicable_operators(values_, applicable_);
  const std::vector<int>& preferred =
      options_.time_aware_heuristic ? time_preferred_ : heuristic_.preferred();
  if (options_.use_preferred)
    for (const int op : preferred) preferred_flags_[op] = 1;
  const int g = nodes_[id].depth + 1;
  // The partial plan is the path to `id` here. With makespan ties each successor is tried
  // in the network now (and taken back): its own makespan breaks the ties among siblings,
  // which share the parent's h in a lazy search, and those the network refuses go at once.
  const int size = partial_.size();
  for (const int op : applicable_) {
    if (!successor(op)) continue;
    int tie = -1;
    if (options_.makespan_ties) {
      if (!append_ops(op)) {
        ++result_.stn_pruned;
        pruned_ = true;
        continue;
      }
      const double time = partial_.makespan_bound();
      partial_.truncate(size);
      if (time >= options_.makespan_bound - 1e-9) {
        ++result_.bound_pruned;
        pruned_ = true;
        continue;
      }
      tie = static_cast<int>(std::min(2e9, time / options_.epsilon));
    }
    ++result_.generated;
    queues_[0].push(options_.weight, g, h, tie, {id, op});
    if (preferred_flags_[op]) queues_[1].push(options_.weight, g, h, tie, {id, op});
  }
  if (options_.use_preferred)
    for (const int op : preferred) preferred_flags_[op] = 0;
}

SnapSearchResult SnapSearch::run() {
  Timer timer;
  preferred_flags_.assign(task_.num_operators(), 0);
  if (options_.time_aware_heuristic ||
      (options_.prune_by_relaxed_bound && std::isfinite(options_.makespan_bound)))
    relaxed_bound_.emplace(snaps_);
  values_ = task_.initial_state;
  running_.clear();
  packer_.pack(values_, packed_.data());
  const int root = 0;
  nodes_.push_back({-1, -1, 0, 0, registry_.insert(packed_.data(), running_).first});
  best_time_.push_back(0.0);
  path_nodes_.push_back(root);
  loaded_ = root;
  auto finish = [&](SnapSearchEnd end) {
    result_.end = end;
    result_.seconds = timer.seconds();
    return result_;
  };
  if (is_goal()) return finish(SnapSearchEnd::Found);
  ++result_.evaluated;
  next_values_ = values_;
  const int h0 = evaluate();
  if (h0 == TemporalHeuristic::kDeadEnd) return finish(SnapSearchEnd::Unsolvable);
  best_h_ = h0;
  progress("{}: initial h {}", options_.name, h0);
  expand(root, h0);
  std::vector<int> child_values, child_running;
  long long polls = 0;
  while (true) {
    // By the clock every few pops: one pop can cost milliseconds on a large task.
    if (++polls % 32 == 0 && (result_.limit = limits_.check_now()) != LimitHit::None)
      return finish(SnapSearchEnd::Limit);
    int q = -1;
    for (int i = 0; i < 2; ++i)
      if (!queues_[i].empty() && (q < 0 || turns_[i] < turns_[q])) q = i;
    if (q < 0) return finish(pruned_ ? SnapSearchEnd::Exhausted : SnapSearchEnd::Unsolvable);
    ++turns_[q];
    const Entry e = queues_[q].pop();
    load(e.parent);
    if (!successor(e.op)) continue;
    packer_.pack(next_values_, packed_.data());
    const int known = registry_.find(packed_.data(), next_running_);
    if (known >= 0 && !options_.reopen_shorter) continue;
    sync_to(e.parent);
    const int before = partial_.size();
    if (!append_ops(e.op)) {
      ++result_.stn_pruned;
      pruned_ = true;
      continue;
    }
    const double time = partial_.makespan_bound();
    // A state met again is searched again only through a shorter partial plan.
    if (known >= 0 && time >= best_time_[known] - options_.epsilon / 2) {
      partial_.truncate(before);
      continue;
    }
    if (time >= options_.makespan_bound - 1e-9 ||
        (relaxed_bound_ &&
         (lower_bound_ = relaxed_lower_bound()) >= options_.makespan_bound - 1e-9)) {
      ++result_.bound_pruned;
      pruned_ = true;
      partial_.truncate(before);
      continue;
    }
    int state = known;
    if (state < 0) {
      state = registry_.insert(packed_.data(), next_running_).first;
      best_time_.push_back(time);
    } else {
      best_time_[state] = time;
    }
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({e.parent, e.op, nodes_[e.parent].depth + 1, partial_.size(), state});
    path_nodes_.push_back(id);
    child_values.swap(next_values_);
    child_running.swap(next_running_);
    values_.swap(child_values);
    running_.swap(child_running);
    loaded_ = id;
    if (is_goal()) {
      result_.snaps = path_to(id);
      progress("{}: plan of {} happenings, {} expanded, {} evaluated, {} pruned by the network",
               options_.name, result_.snaps.size(), result_.expanded, result_.evaluated,
               result_.stn_pruned);
      return finish(SnapSearchEnd::Found);
    }
    ++result_.evaluated;
    const int h = evaluate();
    if (h == TemporalHeuristic::kDeadEnd) continue;
    if (h < best_h_) {
      best_h_ = h;
      turns_[1] -= options_.boost;
      verbose("{}: h {} after {} expanded, {} evaluated", options_.name, h, result_.expanded,
              result_.evaluated);
    }
    expand(id, h);
  }
}

}  // namespace

SnapSearchResult snap_search(const SnapActions& snaps, TemporalHeuristic& heuristic,
                             ResourceLimits& limits, const SnapSearchOptions& options) {
  SnapSearch search(snaps, heuristic, limits, options);
  return search.run();
}

}  // namespace mars::planner::temporal
