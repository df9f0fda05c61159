#include "reactive/tprime/ts_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <unordered_map>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "reactive/tprime/ts_binary.h"
#include "reactive/tprime/ts_meta.h"

namespace mars::reactive {
namespace {

using nlohmann::json;

template <typename Values>
json int_array(const Values& values) {
  json out = json::array();
  out.get_ref<json::array_t&>().reserve(values.size());
  for (const auto& v : values) out.push_back(static_cast<long long>(v));
  return out;
}

// The arrays that grow with T' ("states", "transitions" and the per-state fields), read by
// a scanner straight into integers (a DOM of 10^6 small JSON values is what made loading
// slow); the rest goes to nlohmann's parser.
using Captured = std::unordered_map<std::string, std::vector<long long>>;

std::vector<std::string> array_keys() {
  std::vector<std::string> keys = {"states", "transitions"};
  TransitionSystem none;
  for_each_state_field(
      none, [&](const char* name, auto&, long long, long long) { keys.push_back(name); });
  return keys;
}

// Cuts the captured top-level arrays out of the text and reads their integers with
// std::from_chars; the rest (task, options, kernels: small) goes to nlohmann's DOM parser.
// Malformed text either fails here with the key named or in the DOM parse of the rest.
std::string extract_int_arrays(const std::string& text, const std::string& file,
                               Captured& captured) {
  const std::vector<std::string> captured_keys = array_keys();
  std::string rest;
  rest.reserve(text.size() / 8);
  std::size_t copied = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  int depth = 0;
  std::string last_string;  // the last string seen at depth 1: a key when ':' follows
  bool after_key = false;
  auto is_space = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
  while (i < n) {
    const char c = text[i];
    if (c == '"') {
      std::size_t e = i + 1;
      while (e < n && text[e] != '"') e += text[e] == '\\' ? 2 : 1;
      if (depth == 1) last_string.assign(text, i + 1, std::min(e, n) - i - 1);
      i = e + 1;
      continue;
    }
    if (c == ':' && depth == 1) {
      after_key = true;
      ++i;
      continue;
    }
    if (c == '[' && depth == 1 && after_key &&
        std::find(captured_keys.begin(), captured_keys.end(), last_string) != captured_keys.end()) {
      std::vector<long long>& out = captured[last_string];
      out.clear();
      std::size_t p = i + 1;
      for (;;) {
        while (p < n && is_space(text[p])) ++p;
        if (p < n && text[p] == ']' && out.empty()) break;
        long long value = 0;
        const auto [end, ec] = std::from_chars(text.data() + p, text.data() + n, value);
        if (ec != std::errc())
          throw InputError::in_file(
              file, fmt::format("key '{}[{}]': expected an integer", last_string, out.size()));
        out.push_back(value);
        p = static_cast<std::size_t>(end - text.data());
        while (p < n && is_space(text[p])) ++p;
        if (p < n && text[p] == ',') {
          ++p;
          continue;
        }
        if (p < n && text[p] == ']') break;
        throw InputError::in_file(
            file, fmt::format("key '{}[{}]': expected an integer", last_string, out.size()));
      }
      rest.append(text, copied, i - copied);
      rest += "[]";
      copied = p + 1;
      i = p + 1;
      after_key = false;
      continue;
    }
    if (c == '{' || c == '[') ++depth;
    if (c == '}' || c == ']') --depth;
    if (!is_space(c)) after_key = false;
    ++i;
  }
  rest.append(text, std::min(copied, n), std::string::npos);
  return rest;
}

const std::vector<long long>& captured_array(const Captured& captured, const std::string& key,
                                             const std::string& file) {
  auto it = captured.find(key);
  if (it == captured.end())
    throw InputError::in_file(file, fmt::format("key '{}': missing (an array of integers)", key));
  return it->second;
}

void check_range(const std::vector<long long>& values, const std::string& key, long long lo,
                 long long hi, const std::string& file) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] < lo || values[i] > hi)
      throw InputError::in_file(file, fmt::format("key '{}[{}]': {} is out of range [{}, {}]", key,
                                                  i, values[i], lo, hi));
}

void check_length(const std::vector<long long>& values, const std::string& key, long long length,
                  const std::string& file) {
  if (static_cast<long long>(values.size()) != length)
    throw InputError::in_file(
        file, fmt::format("key '{}': expected {} entries, found {}", key, length, values.size()));
}

}  // namespace

json ts_to_json(const TransitionSystem& ts) {
  json out = ts_meta_to_json(ts);
  out["format"] = "mars-ts";
  out["version"] = kTsFormatVersion;
  std::vector<int> flat;
  flat.reserve(static_cast<std::size_t>(ts.num_states()) * ts.num_variables());
  std::vector<int> values;
  for (int id = 0; id < ts.num_states(); ++id) {
    ts.state(id, values);
    flat.insert(flat.end(), values.begin(), values.end());
  }
  out["states"] = int_array(flat);
  for_each_state_field(ts, [&](const char* name, const auto& column, long long, long long) {
    out[name] = int_array(column.span());
  });
  std::vector<int> transitions;
  transitions.reserve(static_cast<std::size_t>(ts.num_transitions()) * 3);
  ts.for_each_transition([&](int from, int to, int op) {
    transitions.insert(transitions.end(), {from, to, op});
  });
  out["transitions"] = int_array(transitions);
  return out;
}

void write_ts_file(const std::string& path, const TransitionSystem& ts) {
  write_file_atomically(path, ts_to_json(ts).dump() + "\n");
}

TransitionSystem read_ts_json_text(const std::string& text, const std::string& path) {
  Captured captured;
  const std::string rest = extract_int_arrays(text, path, captured);
  json j;
  try {
    j = json::parse(rest);
  } catch (const json::parse_error&) {
    parse_json_text(text, path);  // the same error, located in the file as it is
    throw InputError::in_file(path, "not valid JSON");
  }
  TransitionSystem ts;
  const JsonReader in(path);
  try {
    in.object(j, "");
    expect_file_format(in, j, "mars-ts", "a T' written by `mars extend`");
    const json& version = in.member(j, "version", "");
    if (in.integer(version, "version") != kTsFormatVersion)
      in.fail("version",
              fmt::format("expected {} (written by another mars: extend again)", kTsFormatVersion));
    ts_meta_from_json(j, in, ts);
  } catch (const JsonKeyError& e) {
    throw locate_json_error(e, text);
  }
  const sas::Task& task = ts.task();
  const int vars = task.num_variables();
  const long long count = j["num_states"].get<long long>();

  const std::vector<long long>& flat = captured_array(captured, "states", path);
  check_length(flat, "states", count * vars, path);
  init_states(ts);
  std::vector<planner::PackedWord> packed(ts.packer->num_words());
  std::vector<int> values(vars);
  for (long long s = 0; s < count; ++s) {
    for (int v = 0; v < vars; ++v) {
      const long long value = flat[s * vars + v];
      if (value < 0 || value >= task.variables[v].domain_size())
        throw InputError::in_file(path, fmt::format("key 'states[{}]': value out of range for "
                                                    "variable {}",
                                                    s * vars + v, v));
      values[v] = static_cast<int>(value);
    }
    ts.packer->pack(values, packed.data());
    if (!ts.states->insert(packed.data()).second)
      throw InputError::in_file(path, fmt::format("key 'states': state {} is stored twice", s));
  }
  for_each_state_field(ts, [&](const char* name, auto& column, long long lo, long long hi) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    const std::vector<long long>& raw = captured_array(captured, name, path);
    check_length(raw, name, count, path);
    check_range(raw, name, lo, hi, path);
    column.assign(std::vector<T>(raw.begin(), raw.end()));
  });
  const std::vector<long long>& raw = captured_array(captured, "transitions", path);
  if (raw.size() % 3 != 0)
    throw InputError::in_file(path, "key 'transitions': expected [from, to, operator, ...]");
  std::vector<Transition> transitions;
  transitions.reserve(raw.size() / 3);
  for (std::size_t t = 0; t < raw.size(); t += 3) {
    if (raw[t] < 0 || raw[t] >= count || raw[t + 1] < 0 || raw[t + 1] >= count || raw[t + 2] < 0 ||
        raw[t + 2] >= task.num_operators())
      throw InputError::in_file(
          path, fmt::format("key 'transitions[{}]': state or operator out of range", t));
    transitions.push_back(
        {static_cast<int>(raw[t]), static_cast<int>(raw[t + 1]), static_cast<int>(raw[t + 2])});
  }
  set_transitions(ts, transitions);
  return ts;
}

TransitionSystem read_ts_file(const std::string& path) {
  if (is_ts_binary_file(path)) return read_ts_binary(path);
  return read_ts_json_text(read_file(path), path);
}

}  // namespace mars::reactive
