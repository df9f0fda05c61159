#include "reactive/ts_file.h"

#include <algorithm>
#include <charconv>
#include <unordered_map>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "sas/task_json.h"

namespace mars::reactive {
namespace {

using nlohmann::json;

const char* rejoin_name(Rejoin r) { return r == Rejoin::Next ? "next" : "any"; }
const char* match_name(Match m) { return m == Match::Exact ? "exact" : "kernel"; }

template <typename T>
json int_array(const std::vector<T>& values) {
  json out = json::array();
  out.get_ref<json::array_t&>().reserve(values.size());
  for (const T& v : values) out.push_back(static_cast<long long>(v));
  return out;
}

// The per-state arrays, read by the SAX loader straight into integers (a DOM of 10^6 small
// JSON values is what made loading slow).
using Captured = std::unordered_map<std::string, std::vector<long long>>;
const char* const kCapturedKeys[] = {"states",       "transitions", "kind",       "step",
                                     "changed_var",  "on_plan_step", "cost_to_go", "next_op",
                                     "next_state",   "rejoin_step"};

class Reader {
 public:
  Reader(std::string file, const Captured* captured)
      : file_(std::move(file)), captured_(captured) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError::in_file(file_, fmt::format("key '{}': {}", key, what));
  }
  const json& member(const json& object, const std::string& key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(key, "missing");
    return *it;
  }
  // An array of integers in [lo, hi], of length `length` when given.
  template <typename T>
  std::vector<T> ints(const json& object, const std::string& key, long long lo, long long hi,
                      long long length = -1) const {
    if (captured_ != nullptr) {
      auto it = captured_->find(key);
      if (it != captured_->end()) {
        const std::vector<long long>& values = it->second;
        if (length >= 0 && static_cast<long long>(values.size()) != length)
          fail(key, fmt::format("expected {} entries, found {}", length, values.size()));
        std::vector<T> out;
        out.reserve(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) {
          if (values[i] < lo || values[i] > hi)
            fail(fmt::format("{}[{}]", key, i),
                 fmt::format("{} is out of range [{}, {}]", values[i], lo, hi));
          out.push_back(static_cast<T>(values[i]));
        }
        return out;
      }
    }
    const json& value = member(object, key);
    if (!value.is_array()) fail(key, "expected an array of integers");
    if (length >= 0 && static_cast<long long>(value.size()) != length)
      fail(key, fmt::format("expected {} entries, found {}", length, value.size()));
    std::vector<T> out;
    out.reserve(value.size());
    const auto& array = value.get_ref<const json::array_t&>();
    for (std::size_t i = 0; i < array.size(); ++i) {
      const json& item = array[i];
      if (!item.is_number_integer()) fail(fmt::format("{}[{}]", key, i), "expected an integer");
      const long long v = item.get<long long>();
      if (v < lo || v > hi)
        fail(fmt::format("{}[{}]", key, i), fmt::format("{} is out of range [{}, {}]", v, lo, hi));
      out.push_back(static_cast<T>(v));
    }
    return out;
  }
  std::string string(const json& object, const std::string& key) const {
    const json& value = member(object, key);
    if (!value.is_string()) fail(key, "expected a string");
    return value.get<std::string>();
  }

 private:
  std::string file_;
  const Captured* captured_;
};

// Cuts the captured top-level arrays out of the text and reads their integers with
// std::from_chars; the rest (task, options, kernels: small) goes to nlohmann's DOM parser.
// Malformed text either fails here with the key named or in the DOM parse of the rest.
std::string extract_int_arrays(const std::string& text, const std::string& file,
                               Captured& captured) {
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
        std::find(std::begin(kCapturedKeys), std::end(kCapturedKeys), last_string) !=
            std::end(kCapturedKeys)) {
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

TransitionSystem ts_from_parts(const json& j, const Captured* captured, const std::string& file);

json counts_to_json(const SeedCounts& c) {
  return {{"seeds", c.seeds}, {"tried", c.tried}, {"connected", c.connected},
          {"unconnected", c.unconnected}, {"cut", c.cut}};
}

SeedCounts counts_from_json(const json& j) {
  SeedCounts c;
  if (!j.is_object()) return c;
  c.seeds = j.value("seeds", 0);
  c.tried = j.value("tried", 0);
  c.connected = j.value("connected", 0);
  c.unconnected = j.value("unconnected", 0);
  c.cut = j.value("cut", 0);
  return c;
}

// Per step: {"no_effect": {...}, "exogenous": {...}} (figures only: read back leniently).
json steps_to_json(const std::vector<StepFigures>& steps) {
  json out = json::array();
  for (const StepFigures& s : steps)
    out.push_back({{"no_effect", counts_to_json(s.no_effect)},
                   {"exogenous", counts_to_json(s.exogenous)}});
  return out;
}

}  // namespace

json ts_to_json(const TransitionSystem& ts) {
  json kernels = json::array();
  for (const PartialState& kernel : ts.kernels) {
    std::vector<int> flat;
    for (const sas::Fact& f : kernel) {
      flat.push_back(f.var);
      flat.push_back(f.value);
    }
    kernels.push_back(int_array(flat));
  }
  std::vector<int> transitions;
  transitions.reserve(ts.transitions.size() * 3);
  for (const Transition& t : ts.transitions) {
    transitions.push_back(t.from);
    transitions.push_back(t.to);
    transitions.push_back(t.op);
  }
  std::vector<int> kinds;
  for (StateKind k : ts.kind) kinds.push_back(static_cast<int>(k));
  const ExtendFigures& f = ts.figures;
  json out = {
      {"format", "mars-ts"},
      {"version", kTsFormatVersion},
      {"options",
       {{"agent", ts.options.agent},
        {"rejoin", rejoin_name(ts.options.rejoin)},
        {"match", match_name(ts.options.match)},
        {"seed_budget", ts.options.seed_budget},
        {"max_states", ts.options.max_states},
        {"first_situation", ts.options.first_situation},
        {"exogenous", ts.options.exogenous},
        {"static_events", static_events_name(ts.options.static_events)},
        {"exogenous_predicates", ts.options.exogenous_predicates},
        {"prune_unrecoverable", ts.options.prune_unrecoverable}}},
      {"figures",
       {{"states", ts.num_states()},
        {"transitions", ts.transitions.size()},
        {"seeds_no_effect", f.seeds_no_effect},
        {"seeds_exogenous", f.seeds_exogenous},
        {"seeds_connected", f.seeds_connected},
        {"seeds_unconnected", f.seeds_unconnected},
        {"seeds_budget_hit", f.seeds_budget_hit},
        {"seeds_untried", f.seeds_untried},
        {"static_variables", f.static_variables},
        {"steps", steps_to_json(f.steps)},
        {"expansions", f.expansions},
        {"states_pruned", f.states_pruned},
        {"transitions_pruned", f.transitions_pruned},
        {"state_budget_hit", f.state_budget_hit},
        {"time_limit_hit", f.time_limit_hit},
        {"seconds", f.seconds}}},
      {"plan", {{"operators", int_array(ts.plan.operators)}, {"cost", ts.plan.cost}}},
      {"num_variables", ts.states.num_variables()},
      {"num_states", ts.num_states()},
      {"plan_states", int_array(ts.plan_state_ids)},
      {"kernels", std::move(kernels)},
      {"states", int_array(ts.states.flat())},
      {"kind", int_array(kinds)},
      {"step", int_array(ts.step)},
      {"changed_var", int_array(ts.changed_var)},
      {"transitions", int_array(transitions)},
      {"on_plan_step", int_array(ts.on_plan_step)},
      {"cost_to_go", int_array(ts.cost_to_go)},
      {"next_op", int_array(ts.next_op)},
      {"next_state", int_array(ts.next_state)},
      {"rejoin_step", int_array(ts.rejoin_step)},
      {"task", sas::task_to_json(ts.task)},
      {"source", sas::pddl_text_to_source(ts.pddl)}};
  return out;
}

void write_ts_file(const std::string& path, const TransitionSystem& ts) {
  write_file_atomically(path, ts_to_json(ts).dump() + "\n");
}

TransitionSystem ts_from_json(const json& j, const std::string& file) {
  return ts_from_parts(j, nullptr, file);
}

namespace {

TransitionSystem ts_from_parts(const json& j, const Captured* captured, const std::string& file) {
  Reader r(file, captured);
  if (!j.is_object()) r.fail("(root)", "expected a JSON object");
  if (!j.contains("format") || j["format"] != "mars-ts")
    r.fail("format", "expected \"mars-ts\" (is this a ts.json written by `mars extend`?)");
  if (!j.contains("version") || j["version"] != kTsFormatVersion)
    r.fail("version", fmt::format("expected {}", kTsFormatVersion));
  TransitionSystem ts;
  ts.task = sas::task_from_json(r.member(j, "task"), file, "task");
  const sas::Task& task = ts.task;
  const long long ops = task.num_operators();

  const json& options = r.member(j, "options");
  if (!options.is_object()) r.fail("options", "expected an object");
  ts.options.agent = r.string(options, "agent");
  const std::string rejoin = r.string(options, "rejoin");
  const std::string match = r.string(options, "match");
  if (rejoin != "next" && rejoin != "any") r.fail("options.rejoin", "expected next or any");
  if (match != "kernel" && match != "exact") r.fail("options.match", "expected kernel or exact");
  ts.options.rejoin = rejoin == "next" ? Rejoin::Next : Rejoin::Any;
  ts.options.match = match == "exact" ? Match::Exact : Match::Kernel;
  ts.options.seed_budget = options.value("seed_budget", ts.options.seed_budget);
  ts.options.max_states = options.value("max_states", ts.options.max_states);
  if (options.contains("static_events")) {
    const json& mode = options["static_events"];
    if (!mode.is_string() ||
        (mode != "off" && mode != "relations" && mode != "all"))
      r.fail("options.static_events", "expected \"off\", \"relations\" or \"all\"");
    ts.options.static_events = parse_static_events(mode.get<std::string>());
  }
  if (options.contains("exogenous_predicates") && options["exogenous_predicates"].is_array())
    for (const json& p : options["exogenous_predicates"])
      if (p.is_string()) ts.options.exogenous_predicates.push_back(p.get<std::string>());
  if (j.contains("source")) ts.pddl = sas::pddl_text_from_source(j["source"]);
  if (j.contains("figures") && j["figures"].is_object()) {
    const json& f = j["figures"];
    ts.figures.seeds_no_effect = f.value("seeds_no_effect", 0LL);
    ts.figures.seeds_exogenous = f.value("seeds_exogenous", 0LL);
    ts.figures.seeds_connected = f.value("seeds_connected", 0LL);
    ts.figures.seeds_unconnected = f.value("seeds_unconnected", 0LL);
    ts.figures.seeds_budget_hit = f.value("seeds_budget_hit", 0LL);
    ts.figures.seeds_untried = f.value("seeds_untried", 0LL);
    ts.figures.static_variables = f.value("static_variables", 0);
    if (f.contains("steps") && f["steps"].is_array())
      for (const json& s : f["steps"])
        ts.figures.steps.push_back(
            {counts_from_json(s.value("no_effect", json())), counts_from_json(s.value("exogenous", json()))});
    ts.figures.expansions = f.value("expansions", 0LL);
    ts.figures.states_pruned = f.value("states_pruned", 0LL);
    ts.figures.transitions_pruned = f.value("transitions_pruned", 0LL);
    ts.figures.state_budget_hit = f.value("state_budget_hit", false);
    ts.figures.time_limit_hit = f.value("time_limit_hit", false);
    ts.figures.seconds = f.value("seconds", 0.0);
  }

  const json& plan = r.member(j, "plan");
  if (!plan.is_object()) r.fail("plan", "expected an object");
  ts.plan.operators = r.ints<int>(plan, "operators", 0, ops - 1);
  for (int op : ts.plan.operators) ts.plan.cost += task.operators[op].cost;
  const int n = ts.plan_length();
  try {
    planner::execute(task, task.initial_state, ts.plan.operators);
  } catch (const InputError& e) {
    r.fail("plan.operators", e.message());
  }
  ts.suffix_cost.assign(n + 1, 0);
  for (int i = n - 1; i >= 0; --i)
    ts.suffix_cost[i] = ts.suffix_cost[i + 1] + task.operators[ts.plan.operators[i]].cost;

  const int vars = task.num_variables();
  const json& num_vars_json = r.member(j, "num_variables");
  if (!num_vars_json.is_number_integer() || num_vars_json.get<long long>() != vars)
    r.fail("num_variables", fmt::format("expected {}, the task's variable count", vars));
  const json& num_states_json = r.member(j, "num_states");
  if (!num_states_json.is_number_integer() || num_states_json.get<long long>() < n + 1)
    r.fail("num_states", "expected an integer at least the plan length + 1");
  const long long count = num_states_json.get<long long>();
  std::vector<int> flat = r.ints<int>(j, "states", 0, 1 << 30, count * vars);
  for (long long s = 0; s < count; ++s)
    for (int v = 0; v < vars; ++v)
      if (flat[s * vars + v] >= task.variables[v].domain_size())
        r.fail(fmt::format("states[{}]", s * vars + v),
               fmt::format("value out of range for variable {}", v));
  const int duplicate = ts.states.assign(vars, std::move(flat));
  if (duplicate >= 0) r.fail("states", fmt::format("state {} is stored twice", duplicate));

  ts.plan_state_ids = r.ints<int>(j, "plan_states", 0, count - 1, n + 1);
  const json& kernels = r.member(j, "kernels");
  if (!kernels.is_array() || static_cast<int>(kernels.size()) != n + 1)
    r.fail("kernels", fmt::format("expected {} kernels", n + 1));
  for (int i = 0; i <= n; ++i) {
    const std::string key = fmt::format("kernels[{}]", i);
    const json& k = kernels[i];
    if (!k.is_array() || k.size() % 2 != 0) r.fail(key, "expected [var, value, ...]");
    PartialState kernel;
    for (std::size_t p = 0; p < k.size(); p += 2) {
      if (!k[p].is_number_integer() || !k[p + 1].is_number_integer())
        r.fail(key, "expected integers");
      const int var = k[p].get<int>();
      const int value = k[p + 1].get<int>();
      if (var < 0 || var >= vars || value < 0 || value >= task.variables[var].domain_size())
        r.fail(fmt::format("{}[{}]", key, p), "fact out of range");
      kernel.push_back({var, value});
    }
    ts.kernels.push_back(std::move(kernel));
  }
  std::vector<int> kinds = r.ints<int>(j, "kind", 0, 3, count);
  for (int k : kinds) ts.kind.push_back(static_cast<StateKind>(k));
  ts.step = r.ints<int>(j, "step", 0, n, count);
  ts.changed_var = r.ints<int>(j, "changed_var", -1, vars - 1, count);
  std::vector<int> flat_t = r.ints<int>(j, "transitions", 0, std::max<long long>(count, ops));
  if (flat_t.size() % 3 != 0) r.fail("transitions", "expected [from, to, operator, ...]");
  for (std::size_t t = 0; t < flat_t.size(); t += 3) {
    if (flat_t[t] >= count || flat_t[t + 1] >= count || flat_t[t + 2] >= ops)
      r.fail(fmt::format("transitions[{}]", t), "state or operator out of range");
    ts.transitions.push_back({flat_t[t], flat_t[t + 1], flat_t[t + 2]});
  }
  ts.on_plan_step = r.ints<int>(j, "on_plan_step", -1, n, count);
  ts.cost_to_go = r.ints<long long>(j, "cost_to_go", -1, 1LL << 60, count);
  ts.next_op = r.ints<int>(j, "next_op", -1, ops - 1, count);
  ts.next_state = r.ints<int>(j, "next_state", -1, count - 1, count);
  ts.rejoin_step = r.ints<int>(j, "rejoin_step", -1, n, count);
  return ts;
}

}  // namespace

TransitionSystem read_ts_file(const std::string& path) {
  const std::string text = read_file(path);
  Captured captured;
  const std::string rest = extract_int_arrays(text, path, captured);
  json j;
  try {
    j = json::parse(rest);
  } catch (const json::parse_error& e) {
    throw InputError::in_file(path, fmt::format("not valid JSON: {}", e.what()));
  }
  return ts_from_parts(j, &captured, path);
}

}  // namespace mars::reactive
