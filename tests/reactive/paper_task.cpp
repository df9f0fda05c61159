#include "tests/reactive/paper_task.h"

#include <stdexcept>

namespace mars::test {
namespace {

struct Builder {
  sas::Task task;
  int add_binary(const std::string& atom, bool initially) {
    task.variables.push_back({"var" + std::to_string(task.variables.size()),
                              -1,
                              {"Atom " + atom, "NegatedAtom " + atom}});
    task.initial_state.push_back(initially ? 0 : 1);
    return task.num_variables() - 1;
  }
  int add_multi(const std::vector<std::string>& atoms, int initial) {
    sas::Variable v{"var" + std::to_string(task.variables.size()), -1, {}};
    for (const auto& a : atoms) v.values.push_back("Atom " + a);
    task.variables.push_back(v);
    task.initial_state.push_back(initial);
    return task.num_variables() - 1;
  }
  void add_op(const std::string& name, std::vector<sas::Fact> pre, std::vector<sas::Fact> eff) {
    sas::Operator op;
    op.name = name;
    std::sort(pre.begin(), pre.end());
    op.preconditions = pre;
    std::sort(eff.begin(), eff.end());
    for (const auto& f : eff) op.effects.push_back({{}, f.var, f.value});
    task.operators.push_back(op);
  }
};

}  // namespace

sas::Task paper_task() {
  Builder b;
  const std::vector<std::string> w = {"w1", "w2", "w3"};
  const int pos = b.add_multi({"at(rover-a, w1)", "at(rover-a, w2)", "at(rover-a, w3)"}, 1);
  const int lander = b.add_multi(
      {"at-lander(lander-l, w2)", "at-lander(lander-l, w3)", "at-lander(lander-l, w4)"}, 0);
  const std::vector<std::pair<int, int>> paths = {{0, 1}, {1, 0}, {0, 2}, {2, 0}, {1, 2}, {2, 1}};
  std::vector<int> path_var;
  for (auto [a, c] : paths)
    path_var.push_back(b.add_binary("path(" + w[a] + ", " + w[c] + ")", true));
  const int store = b.add_multi({"empty(rover-a-store)", "full(rover-a-store)"}, 0);
  const int rock = b.add_binary("rock-at(w1)", true);
  const int have = b.add_binary("have-rock-analysis(rover-a, w1)", false);
  const int comm = b.add_binary("communicated-rock-data(w1)", false);
  for (std::size_t p = 0; p < paths.size(); ++p) {
    auto [a, c] = paths[p];
    b.add_op("navigate rover-a " + w[a] + " " + w[c], {{pos, a}, {path_var[p], 0}}, {{pos, c}});
  }
  b.add_op("sample-rock rover-a rover-a-store w1", {{pos, 0}, {store, 0}, {rock, 0}},
           {{store, 1}, {rock, 1}, {have, 0}});
  b.add_op("drop rover-a rover-a-store", {{store, 1}}, {{store, 0}});
  // visible: w1->w2, w1->w3, w2->w3, w3->w2; lander values: 0 = w2, 1 = w3, 2 = w4.
  const std::vector<std::pair<int, int>> sight = {{0, 0}, {0, 1}, {1, 1}, {2, 0}};
  const std::vector<std::string> lw = {"w2", "w3", "w4"};
  for (auto [x, y] : sight)
    b.add_op("communicate-rock-data rover-a lander-l w1 " + w[x] + " " + lw[y],
             {{pos, x}, {lander, y}, {have, 0}}, {{comm, 0}});
  for (int from = 0; from < 3; ++from)
    for (int to = 0; to < 3; ++to)
      if (from != to)
        b.add_op("relocate lander-l " + lw[from] + " " + lw[to], {{lander, from}}, {{lander, to}});
  for (std::size_t p = 0; p < paths.size(); ++p) {
    auto [a, c] = paths[p];
    b.add_op("block-path dust-storm " + w[a] + " " + w[c], {{path_var[p], 0}}, {{path_var[p], 1}});
  }
  b.task.goal = {{comm, 0}};
  b.task.static_atoms = {"(landing-site w2)", "(landing-site w3)",
                         "(landing-site w4)", "(visible w1 w2)",
                         "(visible w1 w3)",   "(visible w2 w3)",
                         "(visible w3 w2)",   "(store-of rover-a-store rover-a)"};
  sas::validate(b.task);
  return b.task;
}

int operator_index(const sas::Task& task, const std::string& name) {
  for (int op = 0; op < task.num_operators(); ++op)
    if (task.operators[op].name == name) return op;
  throw std::runtime_error("no operator " + name);
}

planner::Plan paper_plan(const sas::Task& task) {
  planner::Plan plan;
  plan.operators = {operator_index(task, "navigate rover-a w2 w1"),
                    operator_index(task, "sample-rock rover-a rover-a-store w1"),
                    operator_index(task, "communicate-rock-data rover-a lander-l w1 w1 w2")};
  plan.cost = 3;
  return plan;
}

std::vector<int> with_atoms(const sas::Task& task, std::vector<int> state,
                            const std::vector<std::string>& true_atoms) {
  for (const std::string& atom : true_atoms) {
    bool found = false;
    for (int var = 0; var < task.num_variables() && !found; ++var)
      for (int value = 0; value < task.variables[var].domain_size(); ++value)
        if (sas::value_name_to_pddl(task.variables[var].values[value]) == atom) {
          state[var] = value;
          found = true;
          break;
        }
    if (!found) throw std::runtime_error("no atom " + atom);
  }
  return state;
}

}  // namespace mars::test
