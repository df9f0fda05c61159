#include "parser/types.h"

#include <algorithm>

namespace mars::pddl {

namespace {
const std::vector<std::string> kNoObjects;
}

int TypeTable::type_id(const std::string& type) const {
  auto it = index_.find(type);
  return it == index_.end() ? -1 : it->second;
}

int TypeTable::object_id(const std::string& object) const {
  auto it = object_index_.find(object);
  return it == object_index_.end() ? -1 : it->second;
}

bool TypeTable::object_id_has_type(int object, int type) const {
  if (type == 0) return true;
  for (int d : object_types_[object])
    if (ancestor_[d][type]) return true;
  return false;
}

int TypeTable::add_type(const std::string& type) {
  auto [it, inserted] = index_.emplace(type, static_cast<int>(names_.size()));
  if (inserted) {
    names_.push_back(type);
    parents_.emplace_back();
  }
  return it->second;
}

TypeTable::TypeTable(const Domain& domain, const Problem* problem) {
  add_type("object");
  for (const TypedName& t : domain.types) {
    const int child = add_type(t.name);
    for (const std::string& parent : t.types) {
      const int p = add_type(parent);
      if (p != child) parents_[child].push_back(p);
    }
  }
  const size_t n = names_.size();
  // Ancestor sets by a walk from each type; n is small (tens), so n^2 bytes is nothing.
  ancestor_.assign(n, std::vector<char>(n, 0));
  std::vector<int> stack;
  for (size_t t = 0; t < n; ++t) {
    auto& anc = ancestor_[t];
    anc[t] = 1;
    anc[0] = 1;
    stack.assign(1, static_cast<int>(t));
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int p : parents_[u]) {
        if (!anc[p]) {
          anc[p] = 1;
          stack.push_back(p);
        }
      }
    }
  }

  ancestors_.assign(n, {});
  for (size_t t = 0; t < n; ++t)
    for (size_t u = 0; u < n; ++u)
      if (ancestor_[t][u]) ancestors_[t].push_back(static_cast<int>(u));

  objects_.assign(n, {});
  // Per type, the id of the last object appended, so an object declared twice (or with an
  // either-type whose members share an ancestor) is listed once.
  std::vector<int> last_added(n, -1);
  auto add_objects = [&](const std::vector<TypedName>& list) {
    for (const TypedName& obj : list) {
      const int id = static_cast<int>(all_objects_.size());
      const auto [it, inserted] = object_index_.try_emplace(obj.name, id);
      const bool fresh = inserted;  // a plain variable: lambdas cannot capture bindings
      if (fresh) {
        all_objects_.push_back(obj.name);
        object_types_.emplace_back();
      }
      const int ordinal = it->second;
      auto add_to = [&](int u) {
        if (last_added[u] == ordinal) return;
        // A repeat declared later than other objects: rare, so a linear look is fine.
        if (!fresh &&
            std::find(objects_[u].begin(), objects_[u].end(), obj.name) != objects_[u].end())
          return;
        objects_[u].push_back(obj.name);
        last_added[u] = ordinal;
      };
      if (obj.types.empty()) add_to(0);
      for (const std::string& type : obj.types) {
        const int d = type_id(type);
        if (d < 0) {  // undefined type (the checks report it): only an object
          add_to(0);
          continue;
        }
        object_types_[ordinal].push_back(d);
        for (int u : ancestors_[d]) add_to(u);
      }
    }
  };
  add_objects(domain.constants);
  if (problem) add_objects(problem->objects);
}

bool TypeTable::has_type(const std::string& type) const { return type_id(type) >= 0; }

bool TypeTable::is_subtype(const std::string& sub, const std::string& super) const {
  if (sub == super) return true;
  const int s = type_id(sub), t = type_id(super);
  if (t == 0) return true;
  if (s < 0 || t < 0) return false;
  return ancestor_[s][t] != 0;
}

const std::vector<std::string>& TypeTable::objects_of(const std::string& type) const {
  const int t = type_id(type);
  return t < 0 ? kNoObjects : objects_[t];
}

std::vector<std::string> TypeTable::objects_of_any(const std::vector<std::string>& types) const {
  if (types.size() == 1) return objects_of(types[0]);
  std::vector<int> wanted;
  for (const std::string& type : types)
    if (const int t = type_id(type); t >= 0) wanted.push_back(t);
  std::vector<std::string> out;
  for (size_t o = 0; o < all_objects_.size(); ++o) {
    bool belongs = false;
    for (int t : wanted) belongs = belongs || object_id_has_type(static_cast<int>(o), t);
    if (belongs) out.push_back(all_objects_[o]);
  }
  return out;
}

const std::vector<std::string>& TypeTable::all_objects() const { return all_objects_; }

bool TypeTable::object_has_type(const std::string& object, const std::string& type) const {
  const int o = object_id(object), t = type_id(type);
  return o >= 0 && t >= 0 && object_id_has_type(o, t);
}

}  // namespace mars::pddl
