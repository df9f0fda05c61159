// The validator's view of a PDDL task: objects and their types, and ground atoms and cost
// terms interned as integer tuples, so that executing a step costs hash look-ups of small
// integer arrays instead of string building. Internal to validate/. The type hierarchy is
// worked out here again on purpose rather than taken from parser/types.h, which the
// translator uses: a bug there must not hide itself from the validator.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "parser/ast.h"

namespace mars::validate {

// Interns tuples of ints (predicate id, argument ids...) as dense ids.
class TupleTable {
 public:
  int find(std::span<const int> tuple) const;
  int intern(std::span<const int> tuple);
  std::span<const int> tuple(int id) const;
  int size() const { return static_cast<int>(starts_.size()); }

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::span<const int> t) const;
    std::size_t operator()(const std::vector<int>& t) const {
      return (*this)(std::span<const int>(t));
    }
  };
  struct Equal {
    using is_transparent = void;
    bool operator()(std::span<const int> a, std::span<const int> b) const;
  };
  std::unordered_map<std::vector<int>, int, Hash, Equal> ids_;
  std::vector<int> data_;            // all tuples, back to back
  std::vector<std::size_t> starts_;  // where tuple i starts in data_
  std::vector<std::size_t> sizes_;
};

class World {
 public:
  World(const pddl::Domain& domain, const pddl::Problem& problem);

  int num_objects() const { return static_cast<int>(object_names_.size()); }
  int object_id(const std::string& name) const;  // -1 when no such object or constant
  const std::string& object_name(int id) const { return object_names_[id]; }
  // The declared type(s) of an object, for messages: "truck" or "(either a b)".
  std::string object_type_text(int id) const;

  // The objects of `types` (a union for `either`), ascending; a stable reference.
  const std::vector<int>& objects_of(const std::vector<std::string>& types);
  // Whether `object` belongs to one of `types` (its own type or a subtype of one).
  bool has_type(int object, const std::vector<std::string>& types) const;
  bool is_known_type(const std::string& type) const;

  int predicate_id(const std::string& name);  // interned on first use
  int function_id(const std::string& name);
  const std::string& predicate_name(int id) const { return predicate_names_[id]; }
  // A ground atom (predicate id, object ids): -1 when it was never interned (so never true).
  int find_atom(std::span<const int> tuple) const { return atoms_.find(tuple); }
  int intern_atom(std::span<const int> tuple) { return atoms_.intern(tuple); }
  int num_atoms() const { return atoms_.size(); }
  std::span<const int> atom_tuple(int atom) const { return atoms_.tuple(atom); }
  std::string atom_text(int atom) const;  // "(at rover-a w1)"
  std::string tuple_text(std::span<const int> tuple, bool function = false) const;

  // The :init value of a ground function term (function id, object ids), when it has one.
  std::optional<double> function_value(std::span<const int> tuple) const;

  // The initial state: one flag per interned atom (atoms interned later are false).
  const std::vector<char>& initial_state() const { return initial_state_; }

 private:
  int type_id(const std::string& name) const;  // -1 when undeclared

  std::vector<std::string> object_names_;
  std::vector<std::vector<std::string>> object_types_;  // as declared
  std::unordered_map<std::string, int> object_ids_;
  std::unordered_map<std::string, int> type_ids_;
  std::vector<std::vector<char>> object_in_type_;  // [type][object]
  std::unordered_map<std::string, std::vector<int>> objects_of_cache_;

  std::vector<std::string> predicate_names_, function_names_;
  std::unordered_map<std::string, int> predicate_ids_, function_ids_;
  TupleTable atoms_, function_terms_;
  std::vector<double> function_values_;
  std::vector<char> initial_state_;
};

}  // namespace mars::validate
