#include "reactive/observed_state.h"

#include <fmt/format.h>

#include <cctype>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"

namespace mars::reactive {
namespace {

[[noreturn]] void fail_at(const std::string& file, const GivenAtom& atom,
                          const std::string& message) {
  if (atom.line > 0) {
    SourceLocation where{file, atom.line, atom.column};
    throw InputError(where, message, render_diagnostic(where, message, atom.source_line));
  }
  const std::string text =
      atom.key.empty() ? message : fmt::format("key '{}': {}", atom.key, message);
  throw InputError::in_file(file, text);
}

}  // namespace

std::string normalize_atom(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  int depth = 0;
  bool closed = false;
  for (char raw : text) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(raw)));
    if (c == '(' || c == ')' || std::isspace(static_cast<unsigned char>(c))) {
      if (!word.empty()) {
        if (depth != 1 || closed) return {};
        words.push_back(word);
        word.clear();
      }
      if (c == '(') {
        if (depth != 0 || closed) return {};
        ++depth;
      } else if (c == ')') {
        if (depth != 1) return {};
        --depth;
        closed = true;
      }
    } else {
      word += c;
    }
  }
  if (!word.empty() || !closed || words.empty()) return {};
  std::string out = "(" + words[0];
  for (std::size_t i = 1; i < words.size(); ++i) out += " " + words[i];
  return out + ")";
}

AtomIndex::AtomIndex(const sas::Task& task) {
  default_value_.assign(task.num_variables(), -1);
  for (int var = 0; var < task.num_variables(); ++var) {
    const auto& values = task.variables[var].values;
    for (int value = 0; value < static_cast<int>(values.size()); ++value) {
      const std::string& name = values[value];
      if (name.rfind("Atom ", 0) == 0) {
        atoms_.emplace(normalize_atom(sas::value_name_to_pddl(name)), sas::Fact{var, value});
      } else if (default_value_[var] < 0) {
        default_value_[var] = value;  // "<none of those>" or "NegatedAtom ..."
      }
    }
  }
  for (const std::string& atom : task.static_atoms) static_.insert(normalize_atom(atom));
}

const sas::Fact* AtomIndex::find(const std::string& normalized) const {
  auto it = atoms_.find(normalized);
  return it == atoms_.end() ? nullptr : &it->second;
}

std::vector<GivenAtom> atoms_from_state_json(const nlohmann::json& json, const std::string& file) {
  if (!json.is_object())
    throw InputError::in_file(file, "key '(root)': expected an object {\"facts\": [...]}");
  for (auto it = json.begin(); it != json.end(); ++it)
    if (it.key() != "facts" && it.key() != "format" && it.key() != "version" &&
        it.key() != "comment")
      throw InputError::in_file(file, fmt::format("key '{}': unknown key (expected \"facts\")",
                                                  it.key()));
  auto facts = json.find("facts");
  if (facts == json.end()) throw InputError::in_file(file, "key 'facts': missing");
  if (!facts->is_array())
    throw InputError::in_file(file, "key 'facts': expected an array of atoms like \"(at r w)\"");
  std::vector<GivenAtom> out;
  for (std::size_t i = 0; i < facts->size(); ++i) {
    const std::string key = fmt::format("facts[{}]", i);
    if (!(*facts)[i].is_string())
      throw InputError::in_file(file, fmt::format("key '{}': expected a string atom", key));
    out.push_back({(*facts)[i].get<std::string>(), key, 0, 0, {}});
  }
  return out;
}

std::vector<GivenAtom> atoms_from_pddl(const std::string& text, const std::string& file) {
  // A flat scan: either a bare list of atoms, or the atoms inside (:init ...) when the
  // text has one (a whole problem file works too).
  std::vector<std::string> lines{""};
  for (char c : text) {
    if (c == '\n') lines.emplace_back();
    else lines.back() += c;
  }
  struct Token {
    char kind;  // '(' ')' or 'w'
    std::string word;
    int line, column;
  };
  std::vector<Token> tokens;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string& s = lines[l];
    for (std::size_t c = 0; c < s.size();) {
      const char ch = s[c];
      if (ch == ';') break;
      if (std::isspace(static_cast<unsigned char>(ch))) {
        ++c;
      } else if (ch == '(' || ch == ')') {
        tokens.push_back({ch, {}, static_cast<int>(l + 1), static_cast<int>(c + 1)});
        ++c;
      } else {
        std::size_t e = c;
        while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e])) && s[e] != '(' &&
               s[e] != ')' && s[e] != ';')
          ++e;
        tokens.push_back({'w', s.substr(c, e - c), static_cast<int>(l + 1),
                          static_cast<int>(c + 1)});
        c = e;
      }
    }
  }
  auto lower = [](std::string w) {
    for (char& ch : w) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return w;
  };
  auto error_at = [&](const Token& t, const std::string& message) -> InputError {
    SourceLocation where{file, t.line, t.column};
    return InputError(where, message, render_diagnostic(where, message, lines[t.line - 1]));
  };
  std::size_t begin = 0, end = tokens.size();
  for (std::size_t i = 0; i + 1 < tokens.size(); ++i) {
    if (tokens[i].kind == '(' && tokens[i + 1].kind == 'w' && lower(tokens[i + 1].word) == ":init") {
      int depth = 1;
      std::size_t j = i + 2;
      for (; j < tokens.size() && depth > 0; ++j) {
        if (tokens[j].kind == '(') ++depth;
        if (tokens[j].kind == ')') --depth;
      }
      if (depth != 0) throw error_at(tokens[i], "unclosed (:init");
      begin = i + 2;
      end = j - 1;
      break;
    }
  }
  std::vector<GivenAtom> out;
  for (std::size_t i = begin; i < end;) {
    const Token& open = tokens[i];
    if (open.kind != '(') throw error_at(open, "expected '(' opening an atom");
    std::string atom = "(";
    std::size_t j = i + 1;
    for (; j < end && tokens[j].kind == 'w'; ++j)
      atom += (atom.size() > 1 ? " " : "") + tokens[j].word;
    if (j >= end || tokens[j].kind != ')')
      throw error_at(j < end ? tokens[j] : open,
                     "expected a flat atom like (at rover-a w3) (no nesting, no 'not')");
    atom += ")";
    out.push_back({atom, {}, open.line, open.column, lines[open.line - 1]});
    i = j + 1;
  }
  return out;
}

std::vector<GivenAtom> read_state_json_file(const std::string& path) {
  return atoms_from_state_json(parse_json_text(read_file(path), path), path);
}

std::vector<GivenAtom> read_state_pddl_file(const std::string& path) {
  return atoms_from_pddl(read_file(path), path);
}

std::vector<int> state_from_atoms(const sas::Task& task, const AtomIndex& index,
                                  const std::vector<GivenAtom>& atoms, const std::string& file) {
  std::vector<int> state(task.num_variables(), -1);
  std::vector<int> given_by(task.num_variables(), -1);
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    const GivenAtom& atom = atoms[i];
    const std::string normalized = normalize_atom(atom.text);
    if (normalized.empty())
      fail_at(file, atom, fmt::format("'{}' is not an atom like \"(at rover-a w3)\"", atom.text));
    if (normalized.rfind("(not ", 0) == 0 || normalized == "(not)")
      fail_at(file, atom, fmt::format("'{}': list the true atoms only", atom.text));
    const sas::Fact* fact = index.find(normalized);
    if (fact == nullptr) {
      if (index.is_static(normalized)) continue;
      fail_at(file, atom,
              fmt::format("unknown atom '{}': no variable of the task has it (misspelled, "
                          "unreachable, or a static atom that is not true in this task)",
                          normalized));
    }
    if (given_by[fact->var] >= 0 && state[fact->var] != fact->value)
      fail_at(file, atom,
              fmt::format("two values for one variable ({}): '{}' and '{}' exclude each other",
                          task.variables[fact->var].name, normalize_atom(atoms[given_by[fact->var]].text),
                          normalized));
    state[fact->var] = fact->value;
    given_by[fact->var] = static_cast<int>(i);
  }
  for (int var = 0; var < task.num_variables(); ++var) {
    if (state[var] >= 0) continue;
    state[var] = index.default_value(var);
    if (state[var] < 0) {
      std::string options;
      for (const std::string& v : task.variables[var].values)
        options += (options.empty() ? "" : ", ") + sas::value_name_to_pddl(v);
      throw InputError::in_file(
          file, fmt::format("no atom given for variable {}: the state needs one of {}",
                            task.variables[var].name, options));
    }
  }
  return state;
}

}  // namespace mars::reactive
