#include "reactive/observation/observed_state.h"

#include <fmt/format.h>

#include <cctype>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_file.h"
#include "core/utf8.h"

namespace mars::reactive {
namespace {

// Already "(pred a b)": lower case, one space between words, nothing around (what mars
// writes and most callers send): returned as it is, without splitting it into words.
bool normalized_already(const std::string& text) {
  if (text.size() < 3 || text.front() != '(' || text.back() != ')') return false;
  bool space_before = true;  // no word may start with a space, nor be empty
  for (std::size_t i = 1; i + 1 < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '(' || c == ')' || std::isupper(c) || (std::isspace(c) && c != ' ')) return false;
    if (c == ' ' && space_before) return false;
    space_before = c == ' ';
  }
  return !space_before;
}

}  // namespace

std::string normalize_atom(const std::string& text) {
  if (normalized_already(text)) return text;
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

ObservedAtoms atoms_from_state_json(const nlohmann::json& json, const std::string& file) {
  if (!json.is_object())
    throw InputError::in_file(file, "key '(root)': expected an object {\"facts\": [...]}");
  if (std::string other = other_kind_message(json, kObservedStateKind); !other.empty())
    throw InputError::in_file(file, other);
  for (auto it = json.begin(); it != json.end(); ++it)
    if (it.key() != "facts" && it.key() != "false" && it.key() != "format" &&
        it.key() != "version" && it.key() != "comment")
      throw InputError::in_file(
          file,
          fmt::format("key '{}': unknown key (expected \"facts\" and maybe \"false\")", it.key()));
  auto list = [&](const char* name, std::vector<GivenAtom>& out) {
    auto atoms = json.find(name);
    if (atoms == json.end()) return false;
    if (!atoms->is_array())
      throw InputError::in_file(
          file, fmt::format("key '{}': expected an array of atoms like \"(at r w)\"", name));
    for (std::size_t i = 0; i < atoms->size(); ++i) {
      const std::string key = fmt::format("{}[{}]", name, i);
      if (!(*atoms)[i].is_string())
        throw InputError::in_file(file, fmt::format("key '{}': expected a string atom", key));
      out.push_back({(*atoms)[i].get<std::string>(), key, 0, 0, {}});
    }
    return true;
  };
  ObservedAtoms out;
  if (!list("facts", out.true_atoms)) throw InputError::in_file(file, "key 'facts': missing");
  list("false", out.false_atoms);
  return out;
}

ObservedAtoms atoms_from_pddl(const std::string& text, const std::string& file) {
  // The atoms go into the answer (JSON: UTF-8), as the PDDL lexer refuses too.
  if (const auto bad = find_invalid_utf8(text)) {
    const SourceLocation where{file, bad->line, bad->column};
    throw InputError(where, bad->message, render_diagnostic(where, bad->message, bad->line_text));
  }
  // A flat scan: either a bare list of atoms, or the atoms inside (:init ...) when the
  // text has one (a whole problem file works too).
  std::vector<std::string> lines{""};
  for (char c : text) {
    if (c == '\n')
      lines.emplace_back();
    else
      lines.back() += c;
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
        tokens.push_back(
            {'w', s.substr(c, e - c), static_cast<int>(l + 1), static_cast<int>(c + 1)});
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
    if (tokens[i].kind == '(' && tokens[i + 1].kind == 'w' &&
        lower(tokens[i + 1].word) == ":init") {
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
  ObservedAtoms observed;
  std::vector<GivenAtom>& out = observed.true_atoms;
  for (std::size_t i = begin; i < end;) {
    const Token& open = tokens[i];
    if (open.kind != '(') throw error_at(open, "expected '(' opening an atom");
    if (i + 1 < end && tokens[i + 1].kind == 'w' && tokens[i + 1].word == "=") {
      // A numeric value, (= (total-cost) 0): not part of the logical state.
      int depth = 0;
      std::size_t j = i;
      for (; j < end; ++j) {
        if (tokens[j].kind == '(') ++depth;
        if (tokens[j].kind == ')' && --depth == 0) break;
      }
      if (j >= end) throw error_at(open, "unclosed (= ...)");
      i = j + 1;
      continue;
    }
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
  return observed;
}

ObservedAtoms read_state_json_file(const std::string& path) {
  return atoms_from_state_json(parse_json_text(read_file(path), path), path);
}

ObservedAtoms read_state_pddl_file(const std::string& path) {
  return atoms_from_pddl(read_file(path), path);
}

}  // namespace mars::reactive
