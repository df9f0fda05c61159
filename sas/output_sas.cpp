#include "sas/output_sas.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <string_view>

#include "core/error.h"
#include "core/utf8.h"

namespace mars::sas {

// ---------------------------------------------------------------- writing

namespace {

void append_int(std::string& out, long long value) {
  char buffer[24];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  out.append(buffer, end);
}

void append_line_int(std::string& out, long long value) {
  append_int(out, value);
  out += '\n';
}

void append_pair(std::string& out, int a, int b) {
  append_int(out, a);
  out += ' ';
  append_int(out, b);
  out += '\n';
}

}  // namespace

std::string write_output_sas(const Task& task) {
  std::string out;
  out.reserve(4096 + task.operators.size() * 96);
  out += "begin_version\n3\nend_version\nbegin_metric\n";
  out += task.use_metric ? "1\n" : "0\n";
  out += "end_metric\n";
  append_line_int(out, task.num_variables());
  for (const Variable& var : task.variables) {
    out += "begin_variable\n";
    out += var.name;
    out += '\n';
    append_line_int(out, var.axiom_layer);
    append_line_int(out, var.domain_size());
    for (const std::string& value : var.values) {
      out += value;
      out += '\n';
    }
    out += "end_variable\n";
  }
  append_line_int(out, static_cast<long long>(task.mutex_groups.size()));
  for (const MutexGroup& group : task.mutex_groups) {
    out += "begin_mutex_group\n";
    append_line_int(out, static_cast<long long>(group.facts.size()));
    for (const Fact& fact : group.facts) append_pair(out, fact.var, fact.value);
    out += "end_mutex_group\n";
  }
  out += "begin_state\n";
  for (int value : task.initial_state) append_line_int(out, value);
  out += "end_state\nbegin_goal\n";
  append_line_int(out, static_cast<long long>(task.goal.size()));
  for (const Fact& fact : task.goal) append_pair(out, fact.var, fact.value);
  out += "end_goal\n";
  append_line_int(out, task.num_operators());
  std::vector<int> pre_of(task.variables.size(), -1);
  std::vector<char> affected(task.variables.size(), 0);
  for (const Operator& op : task.operators) {
    for (const Fact& fact : op.preconditions) pre_of[fact.var] = fact.value;
    for (const Effect& effect : op.effects) affected[effect.var] = 1;
    out += "begin_operator\n";
    out += op.name;
    out += '\n';
    int prevail = 0;
    for (const Fact& fact : op.preconditions) prevail += affected[fact.var] ? 0 : 1;
    append_line_int(out, prevail);
    for (const Fact& fact : op.preconditions)
      if (!affected[fact.var]) append_pair(out, fact.var, fact.value);
    append_line_int(out, static_cast<long long>(op.effects.size()));
    for (const Effect& effect : op.effects) {
      append_int(out, static_cast<long long>(effect.conditions.size()));
      for (const Fact& cond : effect.conditions) {
        out += ' ';
        append_int(out, cond.var);
        out += ' ';
        append_int(out, cond.value);
      }
      out += ' ';
      append_int(out, effect.var);
      out += ' ';
      append_int(out, pre_of[effect.var]);
      out += ' ';
      append_int(out, effect.value);
      out += '\n';
    }
    append_line_int(out, op.cost);
    out += "end_operator\n";
    for (const Fact& fact : op.preconditions) pre_of[fact.var] = -1;
    for (const Effect& effect : op.effects) affected[effect.var] = 0;
  }
  out += "0\n";
  return out;
}

// ---------------------------------------------------------------- reading

namespace {

class Reader {
 public:
  Reader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  [[noreturn]] void fail(const std::string& message) const {
    SourceLocation where{file_, line_no_, 1};
    throw InputError(where, message, render_diagnostic(where, message, std::string(line_)));
  }

  // Next line without its line break ('\r' tolerated).
  std::string_view next_line(const char* what) {
    if (pos_ >= text_.size()) {
      line_ = {};
      ++line_no_;
      fail(fmt::format("unexpected end of file, expected {}", what));
    }
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string::npos) end = text_.size();
    std::string_view line(text_.data() + pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_no_;
    line_ = line;
    // One '\r' ends a line written on Windows; another one would be part of a name that
    // could not be written back as it was read (the fuzzer found "var0\r\r...").
    if (line.find('\r') != std::string_view::npos)
      fail(fmt::format("a carriage return inside a line, reading {}", what));
    return line;
  }

  void expect(std::string_view keyword) {
    std::string_view line = next_line(std::string(keyword).c_str());
    if (line != keyword) fail(fmt::format("expected '{}'", keyword));
  }

  // A line holding exactly the given number of integers.
  template <std::size_t N>
  std::array<long long, N> ints(const char* what) {
    std::string_view line = next_line(what);
    std::array<long long, N> values{};
    std::size_t count = parse_ints(line, values.data(), N);
    if (count != N) fail(fmt::format("expected {} ({} integer{})", what, N, N == 1 ? "" : "s"));
    return values;
  }

  int count(const char* what, long long max = 1LL << 30) {
    long long value = ints<1>(what)[0];
    if (value < 0 || value > max) fail(fmt::format("{} out of range: {}", what, value));
    // Every counted item takes a line of its own, so a count beyond the bytes left cannot be
    // right; refused before anything is allocated for it (fuzz_sas: 90 bytes declaring 260
    // million variables allocated gigabytes).
    const std::size_t left = text_.size() - std::min(pos_, text_.size());
    if (static_cast<unsigned long long>(value) > left)
      fail(fmt::format("{} is {}, but only {} bytes follow", what, value, left));
    return static_cast<int>(value);
  }

  // Parses all whitespace-separated integers of `line` into `out` (up to `max`); returns
  // how many there were, or max+1 if there were more or a token was not an integer.
  std::size_t parse_ints(std::string_view line, long long* out, std::size_t max) {
    std::size_t n = 0;
    std::size_t i = 0;
    while (true) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) return n;
      if (n == max) return max + 1;
      long long value = 0;
      auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + line.size(), value);
      if (ec != std::errc() || (ptr != line.data() + line.size() && *ptr != ' ' && *ptr != '\t'))
        return max + 1;
      out[n++] = value;
      i = static_cast<std::size_t>(ptr - line.data());
    }
  }

  std::vector<long long> all_ints(const char* what) {
    std::string_view line = next_line(what);
    std::vector<long long> values;
    std::size_t i = 0;
    while (true) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      long long value = 0;
      auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + line.size(), value);
      if (ec != std::errc() || (ptr != line.data() + line.size() && *ptr != ' ' && *ptr != '\t'))
        fail(fmt::format("expected {} (integers)", what));
      values.push_back(value);
      i = static_cast<std::size_t>(ptr - line.data());
    }
    return values;
  }

  bool at_end() {
    while (pos_ < text_.size() && (text_[pos_] == '\n' || text_[pos_] == '\r' ||
                                   text_[pos_] == ' ' || text_[pos_] == '\t')) {
      if (text_[pos_] == '\n') ++line_no_;
      ++pos_;
    }
    return pos_ >= text_.size();
  }

  Fact fact(const Task& task, const char* what) {
    auto [var, value] = ints<2>(what);
    check_fact(task, var, value);
    return {static_cast<int>(var), static_cast<int>(value)};
  }

  void check_fact(const Task& task, long long var, long long value) {
    if (var < 0 || var >= task.num_variables())
      fail(fmt::format("variable {} does not exist (the task has {})", var, task.num_variables()));
    if (value < 0 || value >= task.variables[var].domain_size())
      fail(fmt::format("value {} out of range for var {} (domain size {})", value, var,
                       task.variables[var].domain_size()));
  }

 private:
  const std::string& text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  std::string_view line_;
};

bool fact_var_less(const Fact& a, const Fact& b) { return a.var < b.var; }

}  // namespace

Task read_output_sas(const std::string& text, const std::string& file) {
  // The names go into plan.json (JSON: UTF-8).
  if (const auto bad = find_invalid_utf8(text)) {
    const SourceLocation where{file, bad->line, bad->column};
    throw InputError(where, bad->message, render_diagnostic(where, bad->message, bad->line_text));
  }
  Reader in(text, file);
  Task task;
  in.expect("begin_version");
  if (in.ints<1>("the format version")[0] != 3) in.fail("only output.sas version 3 is supported");
  in.expect("end_version");
  in.expect("begin_metric");
  long long metric = in.ints<1>("the metric (0 or 1)")[0];
  if (metric != 0 && metric != 1) in.fail("the metric must be 0 or 1");
  task.use_metric = metric == 1;
  in.expect("end_metric");

  const int num_vars = in.count("the number of variables");
  task.variables.resize(num_vars);
  for (int v = 0; v < num_vars; ++v) {
    in.expect("begin_variable");
    Variable& var = task.variables[v];
    var.name = std::string(in.next_line("a variable name"));
    if (var.name.empty()) in.fail("empty variable name");
    long long layer = in.ints<1>("the axiom layer")[0];
    if (layer != -1)
      throw UnsupportedError(fmt::format(
          "{}: variable {} is a derived variable (axiom layer {}); mars supports no axioms", file,
          var.name, layer));
    var.axiom_layer = -1;
    const int size = in.count("the domain size");
    if (size < 1) in.fail("a variable needs at least one value");
    var.values.reserve(size);
    for (int i = 0; i < size; ++i) {
      var.values.emplace_back(in.next_line("a value name"));
      if (const std::string bad = bad_value_name(var.values.back()); !bad.empty()) in.fail(bad);
    }
    in.expect("end_variable");
  }

  const int num_mutexes = in.count("the number of mutex groups");
  task.mutex_groups.resize(num_mutexes);
  for (int m = 0; m < num_mutexes; ++m) {
    in.expect("begin_mutex_group");
    const int size = in.count("the mutex group size");
    for (int i = 0; i < size; ++i) task.mutex_groups[m].facts.push_back(in.fact(task, "var value"));
    in.expect("end_mutex_group");
  }

  in.expect("begin_state");
  task.initial_state.resize(num_vars);
  for (int v = 0; v < num_vars; ++v) {
    long long value = in.ints<1>("an initial-state value")[0];
    in.check_fact(task, v, value);
    task.initial_state[v] = static_cast<int>(value);
  }
  in.expect("end_state");

  in.expect("begin_goal");
  const int goal_size = in.count("the number of goal facts");
  for (int i = 0; i < goal_size; ++i) {
    Fact fact = in.fact(task, "goal var value");
    for (const Fact& other : task.goal)
      if (other.var == fact.var) in.fail(fmt::format("the goal mentions var {} twice", fact.var));
    task.goal.push_back(fact);
  }
  std::sort(task.goal.begin(), task.goal.end(), fact_var_less);
  in.expect("end_goal");

  const int num_ops = in.count("the number of operators");
  task.operators.resize(num_ops);
  std::vector<int> pre_of(num_vars, -1);
  for (int o = 0; o < num_ops; ++o) {
    Operator& op = task.operators[o];
    in.expect("begin_operator");
    op.name = std::string(in.next_line("an operator name"));
    const int prevail = in.count("the number of prevail conditions");
    for (int i = 0; i < prevail; ++i) {
      Fact fact = in.fact(task, "prevail var value");
      if (pre_of[fact.var] != -1) in.fail(fmt::format("var {} has two conditions", fact.var));
      pre_of[fact.var] = fact.value;
      op.preconditions.push_back(fact);
    }
    const int num_effects = in.count("the number of effects");
    for (int i = 0; i < num_effects; ++i) {
      std::vector<long long> nums = in.all_ints("an effect line");
      if (nums.empty() || nums[0] < 0 || static_cast<long long>(nums.size()) != 2 * nums[0] + 4)
        in.fail("an effect line is: #conditions (var value)* var pre post");
      Effect effect;
      for (long long c = 0; c < nums[0]; ++c) {
        in.check_fact(task, nums[1 + 2 * c], nums[2 + 2 * c]);
        effect.conditions.push_back(
            {static_cast<int>(nums[1 + 2 * c]), static_cast<int>(nums[2 + 2 * c])});
      }
      const std::size_t base = static_cast<std::size_t>(1 + 2 * nums[0]);
      const long long var = nums[base], pre = nums[base + 1], post = nums[base + 2];
      in.check_fact(task, var, post);
      if (pre != -1) {
        in.check_fact(task, var, pre);
        if (pre_of[var] == -1) {
          pre_of[var] = static_cast<int>(pre);
          op.preconditions.push_back({static_cast<int>(var), static_cast<int>(pre)});
        } else if (pre_of[var] != pre) {
          in.fail(fmt::format("var {} has two different preconditions", var));
        }
      }
      effect.var = static_cast<int>(var);
      effect.value = static_cast<int>(post);
      op.effects.push_back(std::move(effect));
    }
    long long cost = in.ints<1>("the operator cost")[0];
    if (cost < 0) in.fail("negative operator cost");
    op.cost = static_cast<int>(cost);
    in.expect("end_operator");
    for (const Fact& fact : op.preconditions) pre_of[fact.var] = -1;
    std::sort(op.preconditions.begin(), op.preconditions.end(), fact_var_less);
  }

  const int num_axioms = in.count("the number of axioms");
  if (num_axioms != 0)
    throw UnsupportedError(
        fmt::format("{}: the task has {} axioms; mars supports no axioms", file, num_axioms));
  if (!in.at_end()) in.fail("unexpected text after the last section");
  validate(task);
  return task;
}

}  // namespace mars::sas
