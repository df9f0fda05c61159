// The type hierarchy of a domain and which objects (domain constants and problem objects)
// belong to each type. Built once per task; the checks, the translator and the validator
// ask it instead of walking the AST's typed lists themselves.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "parser/ast.h"

namespace mars::pddl {

// Type hierarchy plus the objects (domain constants and problem objects) of each type.
// A type named only as a parent (`truck - vehicle` without declaring vehicle) counts as
// declared, with parent "object"; "object" always exists. Cycles are tolerated here (the
// checks report them): a type on a cycle is a subtype of every type on that cycle.
class TypeTable {
 public:
  TypeTable(const Domain& domain, const Problem* problem);  // problem may be null
  bool has_type(const std::string& type) const;
  bool is_subtype(const std::string& sub,
                  const std::string& super) const;  // reflexive; all <= "object"
  // Constants and objects whose declared type is `type` or a subtype (either-types: an
  // object declared (either a b) belongs to a and to b), in declaration order, no repeats.
  const std::vector<std::string>& objects_of(const std::string& type) const;
  std::vector<std::string> objects_of_any(const std::vector<std::string>& types) const;
  const std::vector<std::string>& all_objects() const;
  bool object_has_type(const std::string& object, const std::string& type) const;

  // Declared types, "object" first, in declaration order.
  const std::vector<std::string>& types() const { return names_; }
  bool has_object(const std::string& object) const { return object_id(object) >= 0; }

  // Dense ids for loops that ask many times (the checks over large problems): a type's id
  // indexes types(), an object's id indexes all_objects(); -1 when unknown.
  int type_id(const std::string& type) const;
  int object_id(const std::string& object) const;
  bool is_subtype_id(int sub, int super) const { return ancestor_[sub][super] != 0; }
  bool object_id_has_type(int object, int type) const;

 private:
  int add_type(const std::string& type);

  std::vector<std::string> names_;
  std::unordered_map<std::string, int> index_;
  std::vector<std::vector<int>> parents_;
  std::vector<std::vector<char>> ancestor_;        // ancestor_[t][u]: t <= u
  std::vector<std::vector<int>> ancestors_;        // the same as lists, t itself included
  std::vector<std::vector<std::string>> objects_;  // by type id
  std::vector<std::string> all_objects_;
  std::unordered_map<std::string, int> object_index_;
  std::vector<std::vector<int>> object_types_;  // declared type ids, by object id
};

}  // namespace mars::pddl
