#include "toy_tasks.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::planner::test {

namespace {

int add_var(sas::Task& task, const std::string& name, std::vector<std::string> values) {
  sas::Variable v;
  v.name = name;
  v.values = std::move(values);
  task.variables.push_back(std::move(v));
  return task.num_variables() - 1;
}

void add_op(sas::Task& task, std::string name, std::vector<sas::Fact> pre,
            std::vector<sas::Effect> effects, int cost = 1) {
  sas::Operator op;
  op.name = std::move(name);
  std::sort(pre.begin(), pre.end());
  op.preconditions = std::move(pre);
  std::sort(effects.begin(), effects.end(), [](const sas::Effect& a, const sas::Effect& b) {
    return a.var != b.var ? a.var < b.var : a.conditions < b.conditions;
  });
  op.effects = std::move(effects);
  op.cost = cost;
  task.operators.push_back(std::move(op));
}

sas::Effect eff(int var, int value, std::vector<sas::Fact> conditions = {}) {
  return sas::Effect{std::move(conditions), var, value};
}

}  // namespace

sas::Task grid_task(int n) {
  sas::Task task;
  auto cell = [n](int x, int y) { return y * n + x; };
  std::vector<std::string> cells;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) cells.push_back(fmt::format("Atom at(c{}-{})", x, y));
  const int robot = add_var(task, "var0", cells);
  const int key = add_var(task, "var1", {"Atom key-at(start)", "Atom holding(key)"});
  const int door = add_var(task, "var2", {"Atom closed(door)", "Atom open(door)"});
  const int wall_x = n / 2;
  const int door_y = n - 1;
  const int key_cell = cell(0, n - 1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (x == wall_x && y != door_y) continue;
      const int dx[] = {1, -1, 0, 0};
      const int dy[] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int nx = x + dx[d], ny = y + dy[d];
        if (nx < 0 || ny < 0 || nx >= n || ny >= n) continue;
        if (nx == wall_x && ny != door_y) continue;
        std::vector<sas::Fact> pre{{robot, cell(x, y)}};
        if (nx == wall_x && ny == door_y) pre.push_back({door, 1});
        add_op(task, fmt::format("move c{}-{} c{}-{}", x, y, nx, ny), pre,
               {eff(robot, cell(nx, ny))});
      }
    }
  add_op(task, "pickup key", {{robot, key_cell}, {key, 0}}, {eff(key, 1)});
  add_op(task, "open door", {{robot, cell(wall_x - 1, door_y)}, {key, 1}, {door, 0}},
         {eff(door, 1)});
  task.initial_state = {cell(0, 0), 0, 0};
  task.goal = {{robot, cell(n - 1, n - 1)}};
  return task;
}

sas::Task logistics_task(int cities, int packages) {
  sas::Task task;
  task.use_metric = true;
  std::vector<int> trucks;
  for (int c = 0; c < cities; ++c)
    trucks.push_back(add_var(
        task, fmt::format("var{}", task.num_variables()),
        {fmt::format("Atom at(t{}, l{}-0)", c, c), fmt::format("Atom at(t{}, l{}-1)", c, c)}));
  std::vector<std::string> plane_values;
  for (int c = 0; c < cities; ++c) plane_values.push_back(fmt::format("Atom at(a, l{}-0)", c));
  const int plane = add_var(task, fmt::format("var{}", task.num_variables()), plane_values);
  // Package values: 2 per city (locations), then one per truck, then the airplane.
  std::vector<int> pkgs;
  for (int p = 0; p < packages; ++p) {
    std::vector<std::string> values;
    for (int c = 0; c < cities; ++c)
      for (int l = 0; l < 2; ++l) values.push_back(fmt::format("Atom at(p{}, l{}-{})", p, c, l));
    for (int c = 0; c < cities; ++c) values.push_back(fmt::format("Atom in(p{}, t{})", p, c));
    values.push_back(fmt::format("Atom in(p{}, a)", p));
    pkgs.push_back(add_var(task, fmt::format("var{}", task.num_variables()), values));
  }
  auto loc = [](int c, int l) { return 2 * c + l; };
  const int in_plane = 3 * cities;
  for (int c = 0; c < cities; ++c) {
    for (int l = 0; l < 2; ++l)
      add_op(task, fmt::format("drive t{} l{}-{} l{}-{}", c, c, l, c, 1 - l), {{trucks[c], l}},
             {eff(trucks[c], 1 - l)}, 2);
    for (int c2 = 0; c2 < cities; ++c2)
      if (c2 != c)
        add_op(task, fmt::format("fly a l{}-0 l{}-0", c, c2), {{plane, c}}, {eff(plane, c2)}, 5);
  }
  for (int p = 0; p < packages; ++p)
    for (int c = 0; c < cities; ++c) {
      const int in_truck = 2 * cities + c;
      for (int l = 0; l < 2; ++l) {
        add_op(task, fmt::format("load p{} t{} l{}-{}", p, c, c, l),
               {{trucks[c], l}, {pkgs[p], loc(c, l)}}, {eff(pkgs[p], in_truck)});
        add_op(task, fmt::format("unload p{} t{} l{}-{}", p, c, c, l),
               {{trucks[c], l}, {pkgs[p], in_truck}}, {eff(pkgs[p], loc(c, l))});
      }
      add_op(task, fmt::format("load-plane p{} l{}-0", p, c), {{plane, c}, {pkgs[p], loc(c, 0)}},
             {eff(pkgs[p], in_plane)});
      add_op(task, fmt::format("unload-plane p{} l{}-0", p, c), {{plane, c}, {pkgs[p], in_plane}},
             {eff(pkgs[p], loc(c, 0))});
    }
  task.initial_state.assign(task.num_variables(), 0);
  for (int p = 0; p < packages; ++p) {
    task.initial_state[pkgs[p]] = loc(p % cities, 1);
    task.goal.push_back({pkgs[p], loc((p + 1) % cities, 1)});
  }
  std::sort(task.goal.begin(), task.goal.end());
  return task;
}

sas::Task conditional_task(int lights) {
  sas::Task task;
  std::vector<int> light, mode;
  for (int i = 0; i < lights; ++i)
    light.push_back(add_var(task, fmt::format("var{}", task.num_variables()),
                            {fmt::format("Atom off(l{})", i), fmt::format("Atom on(l{})", i)}));
  for (int i = 0; i < lights; ++i)
    mode.push_back(
        add_var(task, fmt::format("var{}", task.num_variables()),
                {fmt::format("NegatedAtom armed(l{})", i), fmt::format("Atom armed(l{})", i)}));
  std::vector<sas::Effect> flips;
  for (int i = 0; i < lights; ++i) {
    flips.push_back(eff(light[i], 1, {{light[i], 0}, {mode[i], 1}}));
    flips.push_back(eff(light[i], 0, {{light[i], 1}, {mode[i], 1}}));
  }
  add_op(task, "flip", {}, flips, 1);
  for (int i = 0; i < lights; ++i) {
    add_op(task, fmt::format("arm l{}", i), {{mode[i], 0}}, {eff(mode[i], 1)}, 1);
    add_op(task, fmt::format("disarm l{}", i), {{mode[i], 1}}, {eff(mode[i], 0)}, 1);
  }
  task.initial_state.assign(task.num_variables(), 0);
  // Light 0 starts on: flipping everything at once would switch it off.
  task.initial_state[light[0]] = 1;
  for (int i = 0; i < lights; ++i) task.goal.push_back({light[i], 1});
  return task;
}

sas::Task unsolvable_task() {
  sas::Task task;
  const int room = add_var(task, "var0", {"Atom at(a)", "Atom at(b)", "Atom at(c)"});
  add_op(task, "go a b", {{room, 0}}, {eff(room, 1)});
  add_op(task, "go b a", {{room, 1}}, {eff(room, 0)});
  task.initial_state = {0};
  task.goal = {{room, 2}};
  return task;
}

}  // namespace mars::planner::test
