#include "parser/types.h"

#include <algorithm>

namespace mars::pddl {

namespace {
const std::vector<std::string> kNoObjects;
}

int TypeTable::index_of(const std::string& type) const {
  auto it = index_.find(type);
  return it == index_.end() ? -1 : it->second;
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

  objects_.assign(n, {});
  // Per type, the ordinal of the last object appended, so an object declared twice (or
  // with an either-type whose members share an ancestor) is listed once.
  std::vector<int> last_added(n, -1);
  std::unordered_map<std::string, int> ordinal;
  auto add_objects = [&](const std::vector<TypedName>& list) {
    for (const TypedName& obj : list) {
      auto [ord_it, fresh] = ordinal.try_emplace(obj.name, static_cast<int>(all_objects_.size()));
      if (fresh) all_objects_.push_back(obj.name);
      std::vector<int>& declared = object_types_[obj.name];
      std::vector<int> here;
      for (const std::string& type : obj.types) here.push_back(index_of(type));
      if (here.empty()) here.push_back(0);
      for (int d : here) {
        if (d >= 0) declared.push_back(d);
        for (size_t u = 0; u < n; ++u) {
          const bool belongs = d < 0 ? u == 0 : ancestor_[d][u] != 0;
          if (!belongs || last_added[u] == ord_it->second) continue;
          // A repeat declared later than other objects: rare, so a linear look is fine.
          if (!fresh && std::find(objects_[u].begin(), objects_[u].end(), obj.name) !=
                            objects_[u].end())
            continue;
          objects_[u].push_back(obj.name);
          last_added[u] = ord_it->second;
        }
      }
    }
  };
  add_objects(domain.constants);
  if (problem) add_objects(problem->objects);
}

bool TypeTable::has_type(const std::string& type) const { return index_of(type) >= 0; }

bool TypeTable::is_subtype(const std::string& sub, const std::string& super) const {
  if (sub == super) return true;
  const int s = index_of(sub), t = index_of(super);
  if (t == 0) return true;
  if (s < 0 || t < 0) return false;
  return ancestor_[s][t] != 0;
}

const std::vector<std::string>& TypeTable::objects_of(const std::string& type) const {
  const int t = index_of(type);
  return t < 0 ? kNoObjects : objects_[t];
}

std::vector<std::string> TypeTable::objects_of_any(const std::vector<std::string>& types) const {
  if (types.size() == 1) return objects_of(types[0]);
  std::vector<char> wanted(names_.size(), 0);
  for (const std::string& type : types) {
    const int t = index_of(type);
    if (t >= 0) wanted[t] = 1;
  }
  std::vector<std::string> out;
  for (const std::string& obj : all_objects_) {
    const auto& declared = object_types_.at(obj);
    bool belongs = false;
    for (int d : declared)
      for (size_t u = 0; u < names_.size() && !belongs; ++u)
        belongs = wanted[u] && ancestor_[d][u];
    if (declared.empty() && wanted[0]) belongs = true;
    if (belongs) out.push_back(obj);
  }
  return out;
}

const std::vector<std::string>& TypeTable::all_objects() const { return all_objects_; }

bool TypeTable::object_has_type(const std::string& object, const std::string& type) const {
  auto it = object_types_.find(object);
  if (it == object_types_.end()) return false;
  const int t = index_of(type);
  if (t == 0) return true;
  if (t < 0) return false;
  for (int d : it->second)
    if (ancestor_[d][t]) return true;
  return false;
}

}  // namespace mars::pddl
