// An observed state as a user knows it — true PDDL atoms, from a JSON file
// {"facts": ["(at rover-a w3)", ...]} or a PDDL (:init ...) list — mapped onto the task's
// variables. Errors name the atom or key (exit 31).
#pragma once

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "sas/task.h"

namespace mars::reactive {

// One atom as given, with where it came from for messages.
struct GivenAtom {
  std::string text;  // "(at rover-a w3)"
  std::string key;   // "facts[2]" (JSON) or empty (PDDL)
  int line = 0;      // PDDL only
  int column = 0;
  std::string source_line;
};

// "(At  rover-A w3 )" -> "(at rover-a w3)"; empty when it is not one flat atom.
std::string normalize_atom(const std::string& text);

class AtomIndex {
 public:
  explicit AtomIndex(const sas::Task& task);
  // The fact an atom stands for; nullptr when no variable has it.
  const sas::Fact* find(const std::string& normalized) const;
  bool is_static(const std::string& normalized) const { return static_.count(normalized) > 0; }
  // The value a variable takes when none of its atoms is given ("<none of those>" or the
  // NegatedAtom value), or -1 when every value is an atom.
  int default_value(int var) const { return default_value_[var]; }

 private:
  std::unordered_map<std::string, sas::Fact> atoms_;
  std::unordered_set<std::string> static_;
  std::vector<int> default_value_;
};

// Both throw InputError naming `file` and the key, line or atom.
std::vector<GivenAtom> atoms_from_state_json(const nlohmann::json& json, const std::string& file);
std::vector<GivenAtom> atoms_from_pddl(const std::string& text, const std::string& file);
std::vector<GivenAtom> read_state_json_file(const std::string& path);
std::vector<GivenAtom> read_state_pddl_file(const std::string& path);

// The full state; throws InputError for an unknown atom, two values for one variable, or
// a variable left without a value.
std::vector<int> state_from_atoms(const sas::Task& task, const AtomIndex& index,
                                  const std::vector<GivenAtom>& atoms, const std::string& file);

}  // namespace mars::reactive
