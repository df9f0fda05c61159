// The task's atoms by their PDDL text, in the tables the observation reader looks an observed
// atom up in (reactive/observation/observation.h says what each table means): the values of
// the variables, the compiled-away static atoms, the static atoms that must stay false, the
// irrelevant atoms and the static predicates, all as sorted entries of one array, plus the
// per-variable and per-static-atom facts the reader's rule needs. Built from the task once,
// and stored in the binary T', so that a repair process builds no table before its answer.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "reactive/tprime/column.h"
#include "reactive/tprime/string_table.h"
#include "sas/task.h"

namespace mars::reactive {

struct AtomIndex {
  enum class Kind : std::int32_t {
    Value = 0,            // a = variable, b = value
    StaticAtom = 1,       // a = index into task.static_atoms, b = predicate or -1
    StaticFalse = 2,      // a = index into task.static_false_atoms
    Irrelevant = 3,       // a = index into task.irrelevant_atoms
    StaticPredicate = 4,  // the text is a predicate name; a = index into task.static_predicates
  };
  static constexpr int kKinds = 5;
  struct Entry {
    std::int32_t key;  // the normalized text "(pred a b)", a string of `strings`
    std::int32_t kind;
    std::int32_t a;
    std::int32_t b;
  };

  StringTable strings;
  // Sorted by (text, kind); one entry per text and kind (the first the task has, as a map
  // that keeps the first insertion would).
  Column<Entry> entries;
  // Per variable: the value taken when none of its atoms is listed ("<none of those>" or
  // the first NegatedAtom), or -1; for a static atom kept as a binary variable (T' with
  // static events) its predicate and the text of its atom, else -1.
  Column<std::int32_t> default_value;
  Column<std::int32_t> static_var_predicate;
  Column<std::int32_t> static_var_atom;
  // Per atom of task.static_atoms: its normalized text, and the entry the StaticAtom table
  // has for that text (its index and predicate), or -1 when a variable holds the atom.
  Column<std::int32_t> static_atom_text;
  Column<std::int32_t> static_atom_index;
  Column<std::int32_t> static_atom_predicate;
  // Per static predicate: whether any atom of it is compiled away or kept as a variable.
  Column<std::int32_t> predicate_has_atoms;
  // The entries by (kind, text) hash: open addressing over a power-of-two table of entry
  // numbers (-1 empty) with linear probing, so that finding an atom is a probe or two.
  Column<std::int32_t> table;

  // The entry of `kind` for `text`, or null.
  const Entry* find(Kind kind, std::string_view text) const;
  std::string_view text(const Entry& entry) const { return strings[entry.key]; }
  // Every block of a mapped index now.
  void check_all() const;
};

// The hash of an entry's key, for `table`.
std::uint64_t atom_key_hash(AtomIndex::Kind kind, std::string_view text);

// The index of `task` (normalizing every name once).
std::shared_ptr<const AtomIndex> build_atom_index(const sas::Task& task);

// "(pred a b)" -> "pred".
std::string_view predicate_of_atom(std::string_view normalized_atom);

}  // namespace mars::reactive
