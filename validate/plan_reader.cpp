#include "validate/plan_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "core/utf8.h"
#include "parser/atom_text.h"

namespace mars::validate {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Digits with at most one '.': the numbers of an IPC plan's times and durations.
std::optional<double> number(std::string_view text) {
  if (text.empty() || text == "." || std::count(text.begin(), text.end(), '.') > 1)
    return std::nullopt;
  for (char c : text)
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.') return std::nullopt;
  const double value = std::strtod(std::string(text).c_str(), nullptr);
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

[[noreturn]] void fail_at(const std::string& file, int line, int column, const std::string& message,
                          const std::string& source_line) {
  SourceLocation where{file, line, column};
  throw InputError(where, message, render_diagnostic(where, message, source_line));
}

// Reads one line of an IPC plan. `pos` moves over it; `line_text` is for the caret.
class LineScanner {
 public:
  LineScanner(std::string_view text, const std::string& file, int line)
      : text_(text), file_(file), line_(line) {}

  void skip_blanks() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  bool at_end_or_comment() {
    skip_blanks();
    return pos_ >= text_.size() || text_[pos_] == ';';
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  std::size_t pos() const { return pos_; }
  int column() const { return static_cast<int>(pos_) + 1; }

  // `0:` or `0.000:` before the action, as temporal and some classical planners print.
  std::optional<double> read_timestamp() {
    std::size_t p = pos_;
    while (p < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[p])) || text_[p] == '.'))
      ++p;
    if (p == pos_ || p >= text_.size() || text_[p] != ':') return std::nullopt;
    // "1.2.3:" was skipped before times were read: it still is, and has no time.
    const std::optional<double> value = number(text_.substr(pos_, p - pos_));
    pos_ = p + 1;
    return value;
  }
  // `[1]` or `[1.000]` after the action: a duration (ignored for classical plans).
  std::optional<double> read_duration() {
    skip_blanks();
    if (peek() != '[') return std::nullopt;
    const int start = column();
    std::size_t close = text_.find(']', pos_);
    if (close == std::string_view::npos) fail("missing ']' after the duration", start);
    for (std::size_t p = pos_ + 1; p < close; ++p) {
      char c = text_[p];
      if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && !is_space(c))
        fail("the duration in '[...]' is not a number", static_cast<int>(p) + 1);
    }
    std::string_view inside = text_.substr(pos_ + 1, close - pos_ - 1);
    while (!inside.empty() && is_space(inside.front())) inside.remove_prefix(1);
    while (!inside.empty() && is_space(inside.back())) inside.remove_suffix(1);
    pos_ = close + 1;
    return number(inside);  // "[1.2.3]" reads as no duration, as before durations were read
  }

  PlanStep read_step() {
    try {
      pddl::AtomText atom = pddl::read_atom(text_, pos_, "plan step");
      PlanStep step;
      step.line = line_;
      step.column = atom.column;
      step.action = std::move(atom.name);
      step.args = std::move(atom.args);
      return step;
    } catch (const pddl::AtomSyntaxError& e) {
      fail(e.what(), e.column());
    }
  }

  // "text 'x'", "byte 0x00" or "end of line", for messages about the current position.
  std::string what_is_here() const { return pddl::describe_char_at(text_, pos_); }

  [[noreturn]] void fail(const std::string& message, int column) const {
    fail_at(file_, line_, column, message, std::string(text_));
  }

 private:
  std::string_view text_;
  const std::string& file_;
  int line_;
  std::size_t pos_ = 0;
};

// `; cost = 12 (unit cost)`, `;cost=12`, `; Cost = 7.5 (general cost)`. Other comments are
// free text; a cost comment whose number does not parse is an error, not silently ignored.
std::optional<double> read_cost_comment(std::string_view comment, const std::string& file, int line,
                                        std::size_t comment_column, const std::string& line_text) {
  std::string text = lower(comment);
  std::size_t p = 1;  // after ';'
  auto skip = [&] {
    while (p < text.size() && is_space(text[p])) ++p;
  };
  skip();
  if (text.compare(p, 4, "cost") != 0) return std::nullopt;
  p += 4;
  skip();
  if (p >= text.size() || text[p] != '=') return std::nullopt;
  ++p;
  skip();
  std::size_t start = p;
  while (p < text.size() && (std::isdigit(static_cast<unsigned char>(text[p])) || text[p] == '.' ||
                             text[p] == '-' || text[p] == '+' || text[p] == 'e'))
    ++p;
  const int column = static_cast<int>(comment_column + start) + 1;
  std::string number = text.substr(start, p - start);
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !std::isfinite(value))
    fail_at(file, line, column, "the cost in '; cost = N' is not a number", line_text);
  return value;
}

ParsedPlan parse_ipc(const std::string& text, const std::string& file) {
  // The steps' names go into the answer (JSON: UTF-8).
  if (const auto bad = find_invalid_utf8(text))
    fail_at(file, bad->line, bad->column, bad->message, bad->line_text);
  ParsedPlan plan;
  plan.file = file;
  plan.format = PlanFormat::Ipc;
  int line_number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    const std::string line_text(line);
    LineScanner scan(line, file, line_number);
    if (!scan.at_end_or_comment()) {
      const std::optional<double> time = scan.read_timestamp();
      scan.skip_blanks();
      plan.steps.push_back(scan.read_step());
      plan.timing.push_back({time, scan.read_duration()});
      if (!scan.at_end_or_comment())
        scan.fail(fmt::format("unexpected {} after the plan step (one step per line)",
                              scan.what_is_here()),
                  scan.column());
    }
    if (scan.peek() == ';') {
      auto cost =
          read_cost_comment(line.substr(scan.pos()), file, line_number, scan.pos(), line_text);
      if (cost) {
        if (plan.reported_cost)
          fail_at(file, line_number, static_cast<int>(scan.pos()) + 1,
                  "a second '; cost = N' line (the plan may state its cost once)", line_text);
        plan.reported_cost = cost;
      }
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return plan;
}

ParsedPlan parse_json(const std::string& text, const std::string& file) {
  return read_json_text(text, file, [&](const nlohmann::json& json) {
    const JsonReader in(file);
    in.object(json, "");
    expect_file_format(in, json, "mars-plan", "a plan.json written by `mars plan`");
    if (in.integer(in.member(json, "version", ""), "version") != 1)
      in.fail("version", "expected 1, the only plan.json version this mars reads");
    const auto& steps = in.array(in.member(json, "plan", ""), "plan");

    ParsedPlan plan;
    plan.file = file;
    plan.format = PlanFormat::Json;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string key = json_index("plan", i);
      const auto* action = in.find(steps[i], "action", key);
      if (!action || !action->is_string())
        in.fail(key + ".action", "expected a string like \"(navigate rover-a w2 w1)\"");
      const std::string action_text = action->get<std::string>();
      LineScanner scan(action_text, file, 0);
      scan.skip_blanks();
      try {
        PlanStep step = scan.read_step();
        if (!scan.at_end_or_comment())
          scan.fail(fmt::format("unexpected {} after the step", scan.what_is_here()),
                    scan.column());
        step.line = 0;
        step.column = 0;
        plan.steps.push_back(std::move(step));
      } catch (const InputError& e) {
        in.fail(key + ".action", fmt::format("\"{}\": {}", action_text, e.message()));
      }
      // A temporal plan's steps: "start" and "duration", numbers >= 0.
      StepTiming& timing = plan.timing.emplace_back();
      for (auto [name, into] :
           {std::pair{"start", &timing.time}, std::pair{"duration", &timing.duration}}) {
        const auto* value = in.find(steps[i], name, key);
        if (!value) continue;
        const std::string value_key = key + "." + name;
        *into = in.number(*value, value_key);
        if (!std::isfinite(**into) || **into < 0) in.fail(value_key, "must be a number >= 0");
      }
    }
    if (const auto* cost = in.find(json, "cost", "")) plan.reported_cost = in.number(*cost, "cost");
    if (const auto* temporal = in.find(json, "temporal", ""))
      plan.temporal = in.boolean(*temporal, "temporal");
    if (const auto* makespan = in.find(json, "makespan", ""))
      plan.reported_makespan = in.number(*makespan, "makespan");
    if (const auto* epsilon = in.find(json, "epsilon", "")) {
      plan.epsilon = in.number(*epsilon, "epsilon");
      if (!(*plan.epsilon > 0) || !std::isfinite(*plan.epsilon))
        in.fail("epsilon", "must be a number > 0");
    }
    return plan;
  });
}

}  // namespace

std::string to_string(const PlanStep& step) {
  std::string out = "(" + step.action;
  for (const auto& arg : step.args) out += " " + arg;
  return out + ")";
}

ParsedPlan parse_plan_text(const std::string& input, const std::string& file_name) {
  // A UTF-8 byte-order mark (some Windows editors write one) is not part of the plan.
  const std::string text = input.rfind("\xEF\xBB\xBF", 0) == 0 ? input.substr(3) : input;
  std::size_t first = 0;
  while (first < text.size() && is_space(text[first])) ++first;
  if (first < text.size() && text[first] == '{') return parse_json(text, file_name);
  return parse_ipc(text, file_name);
}

ParsedPlan read_plan(const std::string& path) { return parse_plan_text(read_file(path), path); }

}  // namespace mars::validate
