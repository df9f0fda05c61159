// Reading an observed state as a user writes it: true PDDL atoms from a JSON file
// {"facts": ["(at rover-a w3)", ...], "false": [...]} or a PDDL (:init ...) list (or a whole
// problem file). Mapping the atoms onto the task is reactive/observation/observation.h. Errors name
// the atom or key (exit 31).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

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

// What a state file gives: the atoms seen true, and (JSON "false" key) those seen false.
struct ObservedAtoms {
  std::vector<GivenAtom> true_atoms;
  std::vector<GivenAtom> false_atoms;
};

// All throw InputError naming `file` and the key, line or atom. In PDDL, `(= ...)` entries
// of an :init (numeric values) are skipped.
ObservedAtoms atoms_from_state_json(const nlohmann::json& json, const std::string& file);
ObservedAtoms atoms_from_pddl(const std::string& text, const std::string& file);
ObservedAtoms read_state_json_file(const std::string& path);
ObservedAtoms read_state_pddl_file(const std::string& path);

}  // namespace mars::reactive
