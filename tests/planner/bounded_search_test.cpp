// The one bounded search of the reactive side (planner/bounded_search.h) on a toy space: a
// grid of 5 x 4 cells, one state variable per coordinate, four moves of cost 1 (and
// walking east through the mud of column 2 costs 5), some cells walls. What its callers
// rely on: the cheapest path is found (checked against the grid's own Dijkstra written
// here) with any admissible estimate, the exact estimate expands the path and nothing else,
// dead ends are never expanded, the budget and the limits stop it as they say, a completion
// with a smaller total wins over a goal further away, and draining after a stop still takes
// one.
#include "planner/bounded_search.h"

#include <array>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <map>
#include <queue>
#include <set>

using namespace mars;
using namespace mars::planner;

namespace {

constexpr int kWidth = 5, kHeight = 4;
// Walls: a column at x = 3 with one gap at y = 3.
bool wall(int x, int y) { return x == 3 && y != 3; }
// op = direction: 0 east, 1 west, 2 north, 3 south.
constexpr std::array<std::pair<int, int>, 4> kMoves = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
long long move_cost(int x, int op) { return op == 0 && x == 2 ? 5 : 1; }

std::map<std::pair<int, int>, long long> distances(std::pair<int, int> from);

struct Grid {
  std::pair<int, int> goal{4, 0};
  // The estimate: none (0), the Manhattan distance to the goal, or the cheapest cost to it
  // (both admissible; the exact one leads straight to the goal).
  enum class Estimate { Zero, Manhattan, Exact } kind = Estimate::Zero;
  std::set<std::pair<int, int>> dead;                 // cells the estimate calls dead ends
  std::vector<std::pair<int, int>> completion_cells;  // a completion at each, total 1
  int estimates = 0;

  long long estimate(const std::vector<int>& s) {
    ++estimates;
    if (dead.count({s[0], s[1]})) return kDeadEnd;
    switch (kind) {
      case Estimate::Zero:
        return 0;
      case Estimate::Manhattan:
        return std::abs(s[0] - goal.first) + std::abs(s[1] - goal.second);
      case Estimate::Exact:
        return distances({s[0], s[1]}).at(goal);
    }
    return 0;
  }
  bool is_goal(const std::vector<int>& s, int) const {
    return s[0] == goal.first && s[1] == goal.second;
  }
  template <class Push>
  void completions(const std::vector<int>& s, int, Push&& push) {
    for (std::size_t k = 0; k < completion_cells.size(); ++k)
      if (completion_cells[k] == std::pair{s[0], s[1]}) push(1, 0, static_cast<int>(k));
  }
  template <class Emit>
  void expand(const std::vector<int>& s, int, Emit&& emit) {
    for (int op = 0; op < 4; ++op) {
      const int x = s[0] + kMoves[op].first, y = s[1] + kMoves[op].second;
      if (x < 0 || y < 0 || x >= kWidth || y >= kHeight || wall(x, y)) continue;
      emit(std::vector<int>{x, y}, op, move_cost(s[0], op), -1);
    }
  }
  int tag_of_new(const PackedWord*, int tag) const { return tag; }
};

// The grid's own Dijkstra: the cheapest cost from `from` to every cell.
std::map<std::pair<int, int>, long long> distances(std::pair<int, int> from) {
  std::map<std::pair<int, int>, long long> out;
  using Item = std::pair<long long, std::pair<int, int>>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.push({0, from});
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (out.count(cell)) continue;
    out[cell] = d;
    for (int op = 0; op < 4; ++op) {
      const int x = cell.first + kMoves[op].first, y = cell.second + kMoves[op].second;
      if (x < 0 || y < 0 || x >= kWidth || y >= kHeight || wall(x, y)) continue;
      open.push({d + move_cost(cell.first, op), {x, y}});
    }
  }
  return out;
}

const IntPacker& packer() {
  static const IntPacker p({kWidth, kHeight});
  return p;
}

// The cost of `ops` from `start`, each move checked to be one the grid has.
long long walk(std::vector<int> s, const std::vector<int>& ops) {
  long long cost = 0;
  for (int op : ops) {
    const int x = s[0] + kMoves[op].first, y = s[1] + kMoves[op].second;
    REQUIRE((x >= 0 && y >= 0 && x < kWidth && y < kHeight && !wall(x, y)));
    cost += move_cost(s[0], op);
    s = {x, y};
  }
  return cost;
}

}  // namespace

TEST_CASE("bounded search: the cheapest path on a toy grid, with and without an estimate",
          "[planner][bounded-search]") {
  const std::vector<int> start = {0, 0};
  const long long best = distances({0, 0}).at({4, 0});
  REQUIRE(best == 14);  // around the wall through the gap at y = 3, past the mud
  long long expanded_blind = 0;
  for (auto kind : {Grid::Estimate::Zero, Grid::Estimate::Manhattan, Grid::Estimate::Exact}) {
    INFO("estimate " << static_cast<int>(kind));
    Grid grid;
    grid.kind = kind;
    BoundedSearchOptions options;
    options.max_expansions = 1000;
    options.tie = BoundedSearchOptions::Tie::LowH;
    BoundedSearch<Grid> search(packer(), grid, options);
    REQUIRE(search.run(start) == SearchEnd::Found);
    CHECK(search.found_tag() == -1);  // the goal itself, no completion
    const std::vector<int> path = search.path_to(search.found_node());
    CHECK(walk(start, path) == best);
    CHECK(search.nodes()[search.found_node()].g == best);
    CHECK(search.nodes_to(search.found_node()).size() == path.size());
    std::vector<int> end;
    search.state(search.found_node(), end);
    CHECK(end == std::vector<int>{4, 0});
    if (kind == Grid::Estimate::Zero) {
      expanded_blind = search.expanded();
      CHECK(expanded_blind == 16);  // every cell but the goal costs less than it
    }
    // The exact estimate expands the path's states and no others.
    if (kind == Grid::Estimate::Exact)
      CHECK(search.expanded() == static_cast<long long>(path.size()));
  }
}

TEST_CASE("bounded search: nowhere to go is exhausted, a dead end is never expanded",
          "[planner][bounded-search]") {
  Grid walled;
  walled.dead = {{3, 3}};  // the gap: the east side is out of reach
  BoundedSearch<Grid> search(packer(), walled, {});
  CHECK(search.run({0, 0}) == SearchEnd::Exhausted);
  // The west side's 12 cells (x = 0..2) are expanded, the gap and the east never.
  CHECK(search.expanded() == 12);
  CHECK(search.stopped() == SearchEnd::Exhausted);
  // A start that is a dead end, evaluated lazily, is not even queued.
  Grid lazy;
  lazy.dead = {{0, 0}};
  BoundedSearchOptions options;
  options.lazy = true;
  BoundedSearch<Grid> at_dead_end(packer(), lazy, options);
  CHECK(at_dead_end.run({0, 0}) == SearchEnd::Exhausted);
  CHECK(at_dead_end.expanded() == 0);
}

TEST_CASE("bounded search: the budget and the limits stop it", "[planner][bounded-search]") {
  Grid grid;
  BoundedSearchOptions options;
  options.max_expansions = 5;
  BoundedSearch<Grid> budget(packer(), grid, options);
  CHECK(budget.run({0, 0}) == SearchEnd::Budget);
  CHECK(budget.expanded() == 5);
  CHECK(budget.stopped() == SearchEnd::Budget);

  ResourceLimits spent(0.0, std::nullopt);  // no time at all
  BoundedSearchOptions limited;
  limited.limits = &spent;
  BoundedSearch<Grid> limit(packer(), grid, limited);
  CHECK(limit.run({0, 0}) == SearchEnd::Limit);
  CHECK(limit.limit_hit() == LimitHit::Time);
  CHECK(limit.expanded() == 0);  // polled before the first expansion
}

TEST_CASE("bounded search: a completion with a smaller total wins, draining finds one",
          "[planner][bounded-search]") {
  // A completion at (1, 0) with total 1 is popped before the goal at cost 14.
  Grid grid;
  grid.completion_cells = {{1, 0}};
  BoundedSearch<Grid> search(packer(), grid, {});
  REQUIRE(search.run({0, 0}) == SearchEnd::Found);
  CHECK(search.found_tag() == 0);
  std::vector<int> at;
  search.state(search.found_node(), at);
  CHECK(at == std::vector<int>{1, 0});

  // The budget stops expanding at once; draining still pops the completion queued by then.
  Grid far;
  far.completion_cells = {{0, 1}};
  BoundedSearchOptions options;
  options.max_expansions = 1;
  options.drain_at_stop = true;
  BoundedSearch<Grid> drained(packer(), far, options);
  CHECK(drained.run({0, 0}) == SearchEnd::Found);
  CHECK(drained.stopped() == SearchEnd::Budget);
  CHECK(drained.expanded() == 1);
  options.drain_at_stop = false;
  BoundedSearch<Grid> stopped(packer(), far, options);
  CHECK(stopped.run({0, 0}) == SearchEnd::Budget);
}

TEST_CASE("bounded search: lazy evaluation estimates states when popped, not generated",
          "[planner][bounded-search]") {
  // Run to the goal, both find the cheapest path (the exact estimate is admissible).
  Grid eager, lazy;
  eager.kind = lazy.kind = Grid::Estimate::Exact;
  BoundedSearchOptions options;
  options.tie = BoundedSearchOptions::Tie::LowH;
  BoundedSearch<Grid> a(packer(), eager, options);
  REQUIRE(a.run({0, 0}) == SearchEnd::Found);
  options.lazy = true;
  BoundedSearch<Grid> b(packer(), lazy, options);
  REQUIRE(b.run({0, 0}) == SearchEnd::Found);
  CHECK(b.nodes()[b.found_node()].g == a.nodes()[a.found_node()].g);
  // Eager: an estimate for every state generated. Lazy: at most once a state, and the start
  // once more (before it is queued, a dead end or not).
  CHECK(eager.estimates >= static_cast<int>(a.nodes().size()));
  CHECK(lazy.estimates <= static_cast<int>(b.nodes().size()) + 1);

  // Stopped after three expansions: eager has estimated every state those generated; lazy
  // only the four states it popped (the three expanded, the start among them, and the one
  // popped at the budget) and the start once more, not the successors still queued.
  Grid eager3, lazy3;
  BoundedSearchOptions three;
  three.max_expansions = 3;
  BoundedSearch<Grid> c(packer(), eager3, three);
  REQUIRE(c.run({0, 0}) == SearchEnd::Budget);
  CHECK(eager3.estimates == static_cast<int>(c.nodes().size()));
  three.lazy = true;
  BoundedSearch<Grid> d(packer(), lazy3, three);
  REQUIRE(d.run({0, 0}) == SearchEnd::Budget);
  CHECK(lazy3.estimates == 4 + 1);
  CHECK(d.nodes().size() > 4);
}
