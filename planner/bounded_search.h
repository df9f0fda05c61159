// One bounded best-first search for the reactive side: T''s seed searches (extend), the
// online repair back to the plan, and a helper's search for the fluents another agent
// asked for. The loop, the budgets, the limit polling and the path extraction live here;
// the caller's Space says what a state's estimate is, which successors it has, and when a
// search is done:
//
//   struct Space {
//     long long estimate(const std::vector<int>& state);   // h, or kDeadEnd
//     bool is_goal(const std::vector<int>& state, int node);   // done as it is popped
//     // Completions queued with their own total (f), popped in order with the rest:
//     // push(total, g, tag); the first popped ends the search (repair's ways back).
//     template <class Push> void completions(const std::vector<int>& state, int node, Push&&);
//     // emit(next, op, cost, tag) for each successor; tag: the caller's per-node number.
//     template <class Emit> void expand(const std::vector<int>& state, int node, Emit&&);
//     // The tag of a state met for the first time (emit's tag, or found from `packed`).
//     int tag_of_new(const PackedWord* packed, int tag);
//   };
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "planner/int_packer.h"
#include "planner/state_registry.h"

namespace mars::planner {

// What estimate() says of a state from which the search cannot succeed.
inline constexpr long long kDeadEnd = std::numeric_limits<long long>::max();

struct BoundedSearchOptions {
  long long max_expansions = 20000;
  // Time and memory, read every kPollEvery expansions (the clock itself: on a large team's
  // task one expansion evaluates hundreds of successors, so an amortised check would look
  // far too rarely). Null: no limits.
  ResourceLimits* limits = nullptr;
  long long weight = 1;  // f = g + weight * h
  // Lazy: h is evaluated when a state is first popped (with its parent's h until then), as
  // lama-first steers; eager: when it is generated, and dead ends are never queued.
  bool lazy = false;
  // Expanded states are closed (never reopened); else a cheaper path reopens a state.
  bool close_expanded = true;
  // Ties on f: the smaller h, the smaller g, or the larger g first.
  enum class Tie { LowH, LowG, HighG } tie = Tie::LowG;
  // At the budget or a limit: stop at once, or stop expanding but still pop what is queued
  // (the completions already found may be the answer).
  bool drain_at_stop = false;
};

enum class SearchEnd { Found, Exhausted, Budget, Limit };

template <typename Space>
class BoundedSearch {
 public:
  static constexpr int kPollEvery = 16;

  struct Node {
    int parent;  // -1 for the root
    int op;
    long long g;
    int tag;
  };

  BoundedSearch(const IntPacker& packer, Space& space, BoundedSearchOptions options)
      : packer_(packer),
        space_(space),
        options_(options),
        registry_(packer),
        packed_(packer.num_words()) {}

  // Searches from `start` (tag `start_tag`). Found: found_node() and found_tag() say where
  // (the completion's tag, or -1 for a goal popped itself).
  SearchEnd run(const std::vector<int>& start, int start_tag = -1) {
    long long h0 = 0;
    if (options_.lazy) {
      h0 = space_.estimate(start);
      if (h0 == kDeadEnd) return SearchEnd::Exhausted;
    }
    add(start, -1, -1, 0, start_tag, h0);
    std::vector<int> state;
    while (!open_.empty()) {
      Entry e = open_.top();
      open_.pop();
      if (e.completion >= 0 || e.completion == kCompletionNoTag) {
        found_node_ = e.node;
        found_tag_ = e.completion == kCompletionNoTag ? -1 : e.completion;
        return SearchEnd::Found;
      }
      if (closed_[e.node] || e.g > nodes_[e.node].g) continue;
      registry_.unpack(e.node, state);
      if (options_.lazy && !e.evaluated) {
        e.h = space_.estimate(state);
        if (e.h == kDeadEnd) continue;
        e.f = e.g + options_.weight * e.h;
        e.second = tie_key(e.g, e.h);
        e.evaluated = true;
        if (!open_.empty() && open_.top() > e) {
          open_.push(e);
          continue;
        }
      }
      if (options_.close_expanded) closed_[e.node] = 1;
      if (space_.is_goal(state, e.node)) {
        found_node_ = e.node;
        found_tag_ = -1;
        return SearchEnd::Found;
      }
      const int node = e.node;
      space_.completions(state, node, [&](long long total, long long g, int tag) {
        open_.push({total, tie_key(g, 0), g, 0, node, true, tag < 0 ? kCompletionNoTag : tag});
      });
      if (stopped_ != SearchEnd::Exhausted) continue;  // draining after a stop
      if (expanded_ >= options_.max_expansions) {
        stopped_ = SearchEnd::Budget;
        if (options_.drain_at_stop) continue;
        return stopped_;
      }
      if (options_.limits != nullptr && expanded_ % kPollEvery == 0 &&
          (limit_hit_ = options_.limits->check_now()) != LimitHit::None) {
        stopped_ = SearchEnd::Limit;
        if (options_.drain_at_stop) continue;
        return stopped_;
      }
      ++expanded_;
      const long long g = e.g;
      const long long parent_h = e.h;
      space_.expand(state, node,
                    [&](const std::vector<int>& next, int op, long long cost, int tag) {
                      add(next, node, op, g + cost, tag, parent_h);
                    });
    }
    return stopped_ == SearchEnd::Exhausted ? SearchEnd::Exhausted : stopped_;
  }

  long long expanded() const { return expanded_; }
  // Why it stopped expanding (Budget, Limit), also when draining found an answer after.
  SearchEnd stopped() const { return stopped_; }
  LimitHit limit_hit() const { return limit_hit_; }  // which limit, when stopped() is Limit
  int found_node() const { return found_node_; }
  int found_tag() const { return found_tag_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const StateRegistry& registry() const { return registry_; }
  void state(int node, std::vector<int>& values) const { registry_.unpack(node, values); }

  // The operators from the root to `node`.
  std::vector<int> path_to(int node) const {
    std::vector<int> ops;
    for (int k = node; nodes_[k].parent >= 0; k = nodes_[k].parent) ops.push_back(nodes_[k].op);
    std::reverse(ops.begin(), ops.end());
    return ops;
  }
  // The nodes from the root's child to `node`, in order.
  std::vector<int> nodes_to(int node) const {
    std::vector<int> chain;
    for (int k = node; nodes_[k].parent >= 0; k = nodes_[k].parent) chain.push_back(k);
    std::reverse(chain.begin(), chain.end());
    return chain;
  }

 private:
  static constexpr int kExpand = -1;
  static constexpr int kCompletionNoTag = -2;

  struct Entry {
    long long f;
    long long second;  // the tie-break on equal f
    long long g;
    long long h;
    int node;
    bool evaluated;  // lazy: h is the node's own (else its parent's)
    int completion;  // kExpand, or a completion (its tag, or kCompletionNoTag)
    bool operator>(const Entry& o) const { return f != o.f ? f > o.f : second > o.second; }
  };

  long long tie_key(long long g, long long h) const {
    switch (options_.tie) {
      case BoundedSearchOptions::Tie::LowH:
        return h;
      case BoundedSearchOptions::Tie::LowG:
        return g;
      case BoundedSearchOptions::Tie::HighG:
        return -g;
    }
    return 0;
  }

  void add(const std::vector<int>& values, int parent, int op, long long g, int tag,
           long long parent_h) {
    packer_.pack(values, packed_.data());
    const auto [id, fresh] = registry_.insert(packed_.data());
    if (fresh) {
      nodes_.push_back({parent, op, g, space_.tag_of_new(packed_.data(), tag)});
      closed_.push_back(0);
    } else if (g < nodes_[id].g && !closed_[id]) {
      nodes_[id] = {parent, op, g, nodes_[id].tag};
    } else {
      return;
    }
    if (options_.lazy) {
      open_.push(
          {g + options_.weight * parent_h, tie_key(g, parent_h), g, parent_h, id, false, kExpand});
      return;
    }
    const long long h = space_.estimate(values);
    if (h == kDeadEnd) return;
    open_.push({g + options_.weight * h, tie_key(g, h), g, h, id, true, kExpand});
  }

  const IntPacker& packer_;
  Space& space_;
  BoundedSearchOptions options_;
  StateRegistry registry_;
  std::vector<PackedWord> packed_;
  std::vector<Node> nodes_;
  std::vector<char> closed_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  long long expanded_ = 0;
  SearchEnd stopped_ = SearchEnd::Exhausted;
  LimitHit limit_hit_ = LimitHit::None;
  int found_node_ = -1;
  int found_tag_ = -1;
};

}  // namespace mars::planner
