#include "reactive/tprime/atom_index.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <unordered_map>

#include "core/hash.h"
#include "parser/atom_text.h"

namespace mars::reactive {

std::string_view predicate_of_atom(std::string_view normalized) {
  const auto end = normalized.find_first_of(" )");
  if (normalized.size() < 2) return {};
  return normalized.substr(1, (end == std::string_view::npos ? normalized.size() : end) - 1);
}

std::uint64_t atom_key_hash(AtomIndex::Kind kind, std::string_view text) {
  Hasher h(text.size());
  h.add(static_cast<std::uint64_t>(kind));
  std::size_t at = 0;
  for (; at + 8 <= text.size(); at += 8) {
    std::uint64_t word;
    std::memcpy(&word, text.data() + at, 8);
    h.add(word);
  }
  std::uint64_t tail = 0;
  std::memcpy(&tail, text.data() + at, text.size() - at);
  h.add(tail);
  return h.finish();
}

const AtomIndex::Entry* AtomIndex::find(Kind kind, std::string_view text) const {
  const auto k = static_cast<std::int32_t>(kind);
  const std::size_t mask = table.size() - 1;
  if (table.empty()) return nullptr;
  std::size_t slot = atom_key_hash(kind, text) & mask;
  for (std::size_t probes = 0; probes <= mask; ++probes, slot = (slot + 1) & mask) {
    const std::int32_t e = table[slot];
    if (e < 0) return nullptr;
    const Entry& entry = entries[static_cast<std::size_t>(e)];
    if (entry.kind == k && strings[entry.key] == text) return &entry;
  }
  return nullptr;
}

void AtomIndex::check_all() const {
  entries.span();
  for (const auto* column :
       {&default_value, &static_var_predicate, &static_var_atom, &static_atom_text,
        &static_atom_index, &static_atom_predicate, &predicate_has_atoms, &table})
    column->span();
}

std::shared_ptr<const AtomIndex> build_atom_index(const sas::Task& task) {
  auto index = std::make_shared<AtomIndex>();
  AtomIndex& out = *index;
  // The reader's tables as maps that keep the first insertion (its rule for duplicates).
  struct Slot {
    int kind, a, b;
  };
  std::unordered_map<std::string, int> text_id;
  auto id_of = [&](const std::string& text) {
    auto [it, fresh] = text_id.emplace(text, out.strings.size());
    if (fresh) out.strings.add(text);
    return it->second;
  };
  std::vector<std::unordered_map<std::string, Slot>> tables(AtomIndex::kKinds);
  auto insert = [&](AtomIndex::Kind kind, const std::string& text, int a, int b) {
    tables[static_cast<int>(kind)].emplace(text, Slot{static_cast<int>(kind), a, b});
  };
  for (std::size_t p = 0; p < task.static_predicates.size(); ++p)
    insert(AtomIndex::Kind::StaticPredicate, task.static_predicates[p], static_cast<int>(p), 0);
  const auto& predicates = tables[static_cast<int>(AtomIndex::Kind::StaticPredicate)];
  auto predicate_index = [&](const std::string& atom) {
    auto it = predicates.find(std::string(predicate_of_atom(atom)));
    return it == predicates.end() ? -1 : it->second.a;
  };

  const int vars = task.num_variables();
  std::vector<std::int32_t> default_value(vars, -1), var_predicate(vars, -1), var_atom(vars, -1);
  for (int var = 0; var < vars; ++var) {
    const auto& values = task.variables[var].values;
    for (int value = 0; value < static_cast<int>(values.size()); ++value) {
      const std::string& name = values[value];
      if (name.rfind("Atom ", 0) == 0) {
        const std::string atom = pddl::normalize_atom(sas::value_name_to_pddl(name));
        insert(AtomIndex::Kind::Value, atom, var, value);
        if (values.size() == 2) var_predicate[var] = predicate_index(atom);
      } else if (default_value[var] < 0) {
        default_value[var] = value;
      }
    }
    if (var_predicate[var] >= 0)
      var_atom[var] = id_of(pddl::normalize_atom(sas::value_name_to_pddl(values[0])));
  }
  const auto& value_table = tables[static_cast<int>(AtomIndex::Kind::Value)];
  const auto& static_table = tables[static_cast<int>(AtomIndex::Kind::StaticAtom)];
  std::vector<std::string> static_text(task.static_atoms.size());
  for (std::size_t i = 0; i < task.static_atoms.size(); ++i) {
    static_text[i] = pddl::normalize_atom(task.static_atoms[i]);
    if (!value_table.count(static_text[i]))
      insert(AtomIndex::Kind::StaticAtom, static_text[i], static_cast<int>(i),
             predicate_index(static_text[i]));
  }
  for (std::size_t i = 0; i < task.static_false_atoms.size(); ++i)
    insert(AtomIndex::Kind::StaticFalse, pddl::normalize_atom(task.static_false_atoms[i]),
           static_cast<int>(i), 0);
  for (std::size_t i = 0; i < task.irrelevant_atoms.size(); ++i)
    insert(AtomIndex::Kind::Irrelevant, pddl::normalize_atom(task.irrelevant_atoms[i]),
           static_cast<int>(i), 0);

  std::vector<std::int32_t> atom_text, atom_index, atom_predicate;
  std::vector<std::int32_t> has_atoms(task.static_predicates.size(), 0);
  for (std::size_t i = 0; i < static_text.size(); ++i) {
    atom_text.push_back(id_of(static_text[i]));
    auto it = static_table.find(static_text[i]);
    atom_index.push_back(it == static_table.end() ? -1 : it->second.a);
    atom_predicate.push_back(it == static_table.end() ? -1 : it->second.b);
  }
  for (const auto& [text, slot] : static_table)
    if (slot.b >= 0) has_atoms[slot.b] = 1;
  for (int p : var_predicate)
    if (p >= 0) has_atoms[p] = 1;

  std::vector<std::pair<std::string, AtomIndex::Entry>> sorted;
  for (const auto& table : tables)
    for (const auto& [text, slot] : table) sorted.push_back({text, {0, slot.kind, slot.a, slot.b}});
  std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) {
    return x.first < y.first || (x.first == y.first && x.second.kind < y.second.kind);
  });
  std::vector<AtomIndex::Entry> entries;
  entries.reserve(sorted.size());
  for (auto& [text, entry] : sorted) {
    entry.key = id_of(text);
    entries.push_back(entry);
  }
  std::size_t size = 16;
  while (size < 2 * entries.size()) size *= 2;
  std::vector<std::int32_t> table(size, -1);
  for (std::size_t e = 0; e < entries.size(); ++e) {
    std::size_t slot =
        atom_key_hash(static_cast<AtomIndex::Kind>(entries[e].kind), out.strings[entries[e].key]) &
        (size - 1);
    while (table[slot] >= 0) slot = (slot + 1) & (size - 1);
    table[slot] = static_cast<std::int32_t>(e);
  }
  out.table.assign(std::move(table));
  out.entries.assign(std::move(entries));
  out.default_value.assign(std::move(default_value));
  out.static_var_predicate.assign(std::move(var_predicate));
  out.static_var_atom.assign(std::move(var_atom));
  out.static_atom_text.assign(std::move(atom_text));
  out.static_atom_index.assign(std::move(atom_index));
  out.static_atom_predicate.assign(std::move(atom_predicate));
  out.predicate_has_atoms.assign(std::move(has_atoms));
  return index;
}

}  // namespace mars::reactive
