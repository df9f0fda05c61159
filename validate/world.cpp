#include "validate/world.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/hash.h"

namespace mars::validate {

std::size_t TupleTable::Hash::operator()(std::span<const int> t) const {
  return static_cast<std::size_t>(hash_values(t));
}

bool TupleTable::Equal::operator()(std::span<const int> a, std::span<const int> b) const {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

int TupleTable::find(std::span<const int> tuple) const {
  auto it = ids_.find(tuple);
  return it == ids_.end() ? -1 : it->second;
}

int TupleTable::intern(std::span<const int> tuple) {
  auto it = ids_.find(tuple);
  if (it != ids_.end()) return it->second;
  const int id = size();
  starts_.push_back(data_.size());
  sizes_.push_back(tuple.size());
  data_.insert(data_.end(), tuple.begin(), tuple.end());
  ids_.emplace(std::vector<int>(tuple.begin(), tuple.end()), id);
  return id;
}

std::span<const int> TupleTable::tuple(int id) const {
  return std::span<const int>(data_.data() + starts_[id], sizes_[id]);
}

namespace {

[[noreturn]] void fail(const std::string& file, const pddl::Location& at,
                       const std::string& message) {
  SourceLocation where{file, at.line, at.column};
  throw InputError(where, message, render_diagnostic(where, message));
}

}  // namespace

World::World(const pddl::Domain& domain, const pddl::Problem& problem) {
  // Types: "object" is the root; a type may name several parents with (either ...).
  std::vector<std::string> type_names{"object"};
  std::vector<std::vector<int>> parents{{}};
  auto add_type = [&](const std::string& name) {
    auto [it, fresh] = type_ids_.emplace(name, static_cast<int>(type_names.size()));
    if (fresh) {
      type_names.push_back(name);
      parents.emplace_back();
    }
    return it->second;
  };
  type_ids_.emplace("object", 0);
  for (const auto& t : domain.types) add_type(t.name);
  for (const auto& t : domain.types) {
    const int id = type_ids_.at(t.name);
    for (const auto& parent : t.types) {
      const int p = add_type(parent);
      if (p != id) parents[id].push_back(p);
    }
  }
  // Objects: domain constants first, then problem objects; a name declared twice keeps
  // all its declared types (the parser reports real duplicates).
  auto add_object = [&](const pddl::TypedName& object) {
    auto [it, fresh] = object_ids_.emplace(object.name, static_cast<int>(object_names_.size()));
    if (fresh) {
      object_names_.push_back(object.name);
      object_types_.emplace_back();
    }
    for (const auto& type : object.types) {
      add_type(type);
      auto& types = object_types_[it->second];
      if (std::find(types.begin(), types.end(), type) == types.end()) types.push_back(type);
    }
  };
  for (const auto& c : domain.constants) add_object(c);
  for (const auto& o : problem.objects) add_object(o);

  const int num_types = static_cast<int>(type_names.size());
  object_in_type_.assign(num_types, std::vector<char>(object_names_.size(), 0));
  std::vector<char> seen(num_types);
  for (int o = 0; o < num_objects(); ++o) {
    // Every ancestor of every declared type; `seen` guards against cyclic declarations.
    std::fill(seen.begin(), seen.end(), 0);
    std::vector<int> stack{0};
    for (const auto& type : object_types_[o]) stack.push_back(type_ids_.at(type));
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      if (seen[t]) continue;
      seen[t] = 1;
      object_in_type_[t][o] = 1;
      for (int p : parents[t]) stack.push_back(p);
    }
  }

  std::vector<int> tuple;
  for (const auto& atom : problem.init) {
    tuple.assign(1, predicate_id(atom.predicate));
    for (const auto& arg : atom.args) {
      const int o = object_id(arg.name);
      if (o < 0)
        fail(problem.file, arg.location,
             fmt::format("'{}' in :init is neither an object nor a constant", arg.name));
      tuple.push_back(o);
    }
    const int id = atoms_.intern(tuple);
    if (id >= static_cast<int>(initial_state_.size())) initial_state_.resize(id + 1, 0);
    initial_state_[id] = 1;
  }
  for (const auto& value : problem.init_values) {
    tuple.assign(1, function_id(value.function.predicate));
    for (const auto& arg : value.function.args) {
      const int o = object_id(arg.name);
      if (o < 0)
        fail(problem.file, arg.location,
             fmt::format("'{}' in :init is neither an object nor a constant", arg.name));
      tuple.push_back(o);
    }
    const int id = function_terms_.intern(tuple);
    if (id >= static_cast<int>(function_values_.size())) function_values_.resize(id + 1, 0);
    function_values_[id] = value.value;
  }
}

int World::object_id(const std::string& name) const {
  auto it = object_ids_.find(name);
  return it == object_ids_.end() ? -1 : it->second;
}

std::string World::object_type_text(int id) const {
  const auto& types = object_types_[id];
  if (types.empty()) return "object";
  if (types.size() == 1) return types.front();
  std::string out = "(either";
  for (const auto& t : types) out += " " + t;
  return out + ")";
}

int World::type_id(const std::string& name) const {
  auto it = type_ids_.find(name);
  return it == type_ids_.end() ? -1 : it->second;
}

bool World::is_known_type(const std::string& type) const { return type_id(type) >= 0; }

const std::vector<int>& World::objects_of(const std::vector<std::string>& types) {
  std::string key;
  for (const auto& t : types) key += t + " ";
  auto it = objects_of_cache_.find(key);
  if (it != objects_of_cache_.end()) return it->second;
  std::vector<int> objects;
  for (int o = 0; o < num_objects(); ++o)
    if (has_type(o, types)) objects.push_back(o);
  return objects_of_cache_.emplace(key, std::move(objects)).first->second;
}

bool World::has_type(int object, const std::vector<std::string>& types) const {
  if (types.empty()) return true;  // untyped: "object"
  for (const auto& type : types) {
    const int t = type_id(type);
    if (t >= 0 && object_in_type_[t][object]) return true;
  }
  return false;
}

int World::predicate_id(const std::string& name) {
  auto [it, fresh] = predicate_ids_.emplace(name, static_cast<int>(predicate_names_.size()));
  if (fresh) predicate_names_.push_back(name);
  return it->second;
}

int World::function_id(const std::string& name) {
  auto [it, fresh] = function_ids_.emplace(name, static_cast<int>(function_names_.size()));
  if (fresh) function_names_.push_back(name);
  return it->second;
}

std::string World::tuple_text(std::span<const int> tuple, bool function) const {
  std::string out = "(" + (function ? function_names_ : predicate_names_)[tuple[0]];
  for (std::size_t i = 1; i < tuple.size(); ++i) out += " " + object_names_[tuple[i]];
  return out + ")";
}

std::string World::atom_text(int atom) const { return tuple_text(atoms_.tuple(atom)); }

std::optional<double> World::function_value(std::span<const int> tuple) const {
  const int id = function_terms_.find(tuple);
  if (id < 0) return std::nullopt;
  return function_values_[id];
}

}  // namespace mars::validate
