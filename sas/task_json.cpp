#include "sas/task_json.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_reader.h"

namespace mars::sas {
namespace {

using nlohmann::json;

json fact_to_json(const Fact& fact) { return json::array({fact.var, fact.value}); }

json facts_to_json(const std::vector<Fact>& facts) {
  json out = json::array();
  for (const Fact& fact : facts) out.push_back(fact_to_json(fact));
  return out;
}

// The SAS+ parts of a task, read with the key path for messages (core/json_reader.h).
class Reader : public JsonReader {
 public:
  using JsonReader::JsonReader;
  Fact fact(const Task& task, const json& value, const std::string& key) const {
    if (!value.is_array() || value.size() != 2) fail(key, "expected [var, value]");
    Fact fact{integer(value[0], key + "[0]"), integer(value[1], key + "[1]")};
    if (fact.var < 0 || fact.var >= task.num_variables()) fail(key, "variable out of range");
    if (fact.value < 0 || fact.value >= task.variables[fact.var].domain_size())
      fail(key, "value out of range for its variable");
    return fact;
  }
  std::vector<Fact> facts(const Task& task, const json& value, const std::string& key) const {
    std::vector<Fact> out;
    const json& list = array(value, key);
    for (std::size_t i = 0; i < list.size(); ++i)
      out.push_back(fact(task, list[i], fmt::format("{}[{}]", key, i)));
    return out;
  }
};

}  // namespace

json task_to_json(const Task& task) {
  json variables = json::array();
  for (const Variable& var : task.variables)
    variables.push_back(
        {{"name", var.name}, {"axiom_layer", var.axiom_layer}, {"values", var.values}});
  json mutexes = json::array();
  for (const MutexGroup& group : task.mutex_groups) mutexes.push_back(facts_to_json(group.facts));
  json operators = json::array();
  for (const Operator& op : task.operators) {
    json effects = json::array();
    for (const Effect& effect : op.effects) {
      json e = json::array({effect.var, effect.value});
      if (!effect.conditions.empty()) e.push_back(facts_to_json(effect.conditions));
      effects.push_back(std::move(e));
    }
    json o = {{"name", op.name},
              {"cost", op.cost},
              {"pre", facts_to_json(op.preconditions)},
              {"eff", std::move(effects)}};
    if (!op.static_true.empty()) o["static_true"] = op.static_true;
    if (!op.static_false.empty()) o["static_false"] = op.static_false;
    operators.push_back(std::move(o));
  }
  return {{"use_metric", task.use_metric},
          {"variables", std::move(variables)},
          {"mutex_groups", std::move(mutexes)},
          {"initial_state", task.initial_state},
          {"goal", facts_to_json(task.goal)},
          {"operators", std::move(operators)},
          {"static_atoms", task.static_atoms},
          {"static_false_atoms", task.static_false_atoms},
          {"static_predicates", task.static_predicates},
          {"irrelevant_atoms", task.irrelevant_atoms}};
}

Task task_from_json(const json& root, const std::string& file, const std::string& prefix) {
  Reader in(file);
  Task task;
  task.use_metric = in.boolean(in.member(root, "use_metric", prefix), prefix + ".use_metric");

  const std::string vars_key = prefix + ".variables";
  const json& vars = in.array(in.member(root, "variables", prefix), vars_key);
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", vars_key, i);
    Variable var;
    var.name = in.string(in.member(vars[i], "name", key), key + ".name");
    var.axiom_layer = in.integer(in.member(vars[i], "axiom_layer", key), key + ".axiom_layer");
    const json& values = in.array(in.member(vars[i], "values", key), key + ".values");
    if (values.empty()) in.fail(key + ".values", "a variable needs at least one value");
    for (std::size_t j = 0; j < values.size(); ++j) {
      const std::string vkey = fmt::format("{}.values[{}]", key, j);
      var.values.push_back(in.string(values[j], vkey));
      if (const std::string bad = bad_value_name(var.values.back()); !bad.empty())
        in.fail(vkey, bad);
    }
    task.variables.push_back(std::move(var));
  }

  const std::string init_key = prefix + ".initial_state";
  const json& init = in.array(in.member(root, "initial_state", prefix), init_key);
  if (init.size() != task.variables.size()) in.fail(init_key, "must give one value per variable");
  for (std::size_t var = 0; var < init.size(); ++var) {
    const std::string key = fmt::format("{}[{}]", init_key, var);
    int value = in.integer(init[var], key);
    if (value < 0 || value >= task.variables[var].domain_size())
      in.fail(key, "value out of range for its variable");
    task.initial_state.push_back(value);
  }

  task.goal = in.facts(task, in.member(root, "goal", prefix), prefix + ".goal");
  const json& mutexes = in.array(in.member(root, "mutex_groups", prefix), prefix + ".mutex_groups");
  for (std::size_t i = 0; i < mutexes.size(); ++i)
    task.mutex_groups.push_back(
        {in.facts(task, mutexes[i], fmt::format("{}.mutex_groups[{}]", prefix, i))});

  const std::string ops_key = prefix + ".operators";
  const json& ops = in.array(in.member(root, "operators", prefix), ops_key);
  task.operators.reserve(ops.size());
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", ops_key, i);
    Operator op;
    op.name = in.string(in.member(ops[i], "name", key), key + ".name");
    op.cost = in.integer(in.member(ops[i], "cost", key), key + ".cost");
    if (op.cost < 0) in.fail(key + ".cost", "must not be negative");
    op.preconditions = in.facts(task, in.member(ops[i], "pre", key), key + ".pre");
    const json& effects = in.array(in.member(ops[i], "eff", key), key + ".eff");
    for (std::size_t j = 0; j < effects.size(); ++j) {
      const std::string ekey = fmt::format("{}.eff[{}]", key, j);
      const json& e = effects[j];
      if (!e.is_array() || (e.size() != 2 && e.size() != 3))
        in.fail(ekey, "expected [var, value] or [var, value, conditions]");
      Effect effect;
      Fact target = in.fact(task, json::array({e[0], e[1]}), ekey);
      effect.var = target.var;
      effect.value = target.value;
      if (e.size() == 3) effect.conditions = in.facts(task, e[2], ekey + "[2]");
      op.effects.push_back(std::move(effect));
    }
    task.operators.push_back(std::move(op));
  }
  // Lists of atoms (or of predicate names) in their canonical text, as mars writes them.
  auto strings = [&](const char* name, std::vector<std::string>& out, bool atoms) {
    if (!root.contains(name)) return;
    const std::string key = prefix + "." + name;
    const json& list = in.array(root[name], key);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string ikey = fmt::format("{}[{}]", key, i);
      out.push_back(in.string(list[i], ikey));
      const std::string bad = atoms ? bad_atom_text(out.back())
                              : bad_atom_text("(" + out.back() + ")").empty()
                                  ? std::string()
                                  : fmt::format("'{}' is not a predicate name", out.back());
      if (!bad.empty()) in.fail(ikey, bad);
    }
  };
  strings("static_atoms", task.static_atoms, true);
  strings("static_false_atoms", task.static_false_atoms, true);
  strings("static_predicates", task.static_predicates, false);
  strings("irrelevant_atoms", task.irrelevant_atoms, true);
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", ops_key, i);
    auto indices = [&](const char* name, std::size_t limit, std::vector<int>& out) {
      if (!ops[i].contains(name)) return;
      const json& list = in.array(ops[i][name], key + "." + name);
      for (std::size_t j = 0; j < list.size(); ++j) {
        const std::string k = fmt::format("{}.{}[{}]", key, name, j);
        const int index = in.integer(list[j], k);
        if (index < 0 || static_cast<std::size_t>(index) >= limit) in.fail(k, "index out of range");
        out.push_back(index);
      }
    };
    indices("static_true", task.static_atoms.size(), task.operators[i].static_true);
    indices("static_false", task.static_false_atoms.size(), task.operators[i].static_false);
  }
  try {
    validate(task);
  } catch (const InternalError& e) {
    in.fail(prefix, e.what());
  }
  return task;
}

}  // namespace mars::sas
