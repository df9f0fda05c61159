// Malformed inputs that are not in the repository: benchmark files (and our good test
// pair) truncated, with parentheses deleted or duplicated, bytes flipped and tokens
// inserted, seeded so a failure can be replayed. The parser and the checks must return
// or throw mars::Error with a location inside the file; never crash, hang or throw
// anything else.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <random>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace mars;

namespace {

struct Outcome {
  int ok = 0, input_errors = 0, unsupported = 0;
};

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
}

// Parses (and checks) `text` as a domain, or as a problem of `domain` when given.
void try_one(const std::string& text, const pddl::Domain* domain, const std::string& what,
             Outcome& outcome) {
  try {
    if (domain) {
      const pddl::Problem p = pddl::parse_problem(text, "mutant.pddl");
      pddl::check_problem(*domain, p, text);
    } else {
      const pddl::Domain d = pddl::parse_domain(text, "mutant.pddl");
      pddl::check_domain(d, text);
    }
    ++outcome.ok;
  } catch (const InputError& e) {
    ++outcome.input_errors;
    if (e.where().line < 1 || e.where().line > count_lines(text) || e.where().column < 1) {
      INFO(what << "\n" << e.what());
      FAIL_CHECK("error location outside the file");
    }
  } catch (const UnsupportedError&) {
    ++outcome.unsupported;
  } catch (const std::exception& e) {
    INFO(what);
    FAIL_CHECK(std::string("not a mars::Error: ") + e.what());
  }
}

void mutate_file(const std::string& text, const pddl::Domain* domain, std::uint32_t seed,
                 Outcome& outcome) {
  std::mt19937 rng(seed);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  std::vector<size_t> parens;
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '(' || text[i] == ')') parens.push_back(i);
  static const char* kTokens[] = {"(",   ")",  "-", "?x",      "either", ":action",   "and",
                                  "not", "=",  "0", "(:types", "forall", "(increase", "\"",
                                  "; ",  "\n", "?", ":",       ")(",     "- -"};
  if (text.empty() || parens.empty()) return;
  // Truncation at evenly spaced and random offsets: premature end of file everywhere.
  for (int k = 0; k < 40; ++k) {
    const size_t at = k < 20 ? text.size() * k / 20 : pick(text.size());
    try_one(text.substr(0, at), domain, fmt::format("seed {} truncate {}", seed, at), outcome);
  }
  for (int k = 0; k < 60; ++k) {
    std::string m = text;
    const int kind = k % 5;
    const size_t p = parens[pick(parens.size())];
    const size_t at = pick(text.size());
    if (kind == 0) m.erase(p, 1);
    if (kind == 1) m.insert(p, 1, m[p]);
    if (kind == 2) m[at] = static_cast<char>(pick(256));
    if (kind == 3) m.insert(at, std::string(" ") + kTokens[pick(std::size(kTokens))] + " ");
    if (kind == 4) {  // several edits at once
      for (int e = 0; e < 4; ++e) {
        const size_t q = pick(m.size());
        m[q] = "()?-: a\n"[pick(8)];
      }
    }
    try_one(m, domain, fmt::format("seed {} mutation {} kind {}", seed, k, kind), outcome);
  }
}

}  // namespace

TEST_CASE("mutated PDDL never crashes the parser or the checks", "[parser][robustness]") {
  std::vector<std::pair<fs::path, fs::path>> pairs = {
      {test::source_dir() / "tests/data/good/domain.pddl",
       test::source_dir() / "tests/data/good/problem.pddl"}};
  const auto instances = test::benchmark_instances();
  if (instances.empty()) {
    WARN("benchmark folder not found: mutating only tests/data/good");
  } else {
    std::map<std::string, int> per_domain;
    for (const auto& i : instances)  // two problems per benchmark domain
      if (per_domain[i.domain_name]++ < 2) pairs.emplace_back(i.domain, i.problem);
  }
  Outcome outcome;
  std::uint32_t seed = 20261213;
  for (const auto& [domain_path, problem_path] : pairs) {
    const std::string domain_text = test::read_text(domain_path);
    const std::string problem_text = test::read_text(problem_path);
    const pddl::Domain domain = pddl::parse_domain(domain_text, domain_path.string());
    INFO(domain_path.string());
    mutate_file(domain_text, nullptr, ++seed, outcome);
    INFO(problem_path.string());
    mutate_file(problem_text, &domain, ++seed, outcome);
  }
  // The mutations must mostly break the files, or the test would prove little.
  CHECK(outcome.input_errors > 10 * outcome.ok);
  WARN(fmt::format("{} mutants: {} still fine, {} bad input, {} unsupported",
                   outcome.ok + outcome.input_errors + outcome.unsupported, outcome.ok,
                   outcome.input_errors, outcome.unsupported));
}

TEST_CASE("random bytes and pathological shapes are bad input", "[parser][robustness]") {
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    std::string junk(static_cast<size_t>(rng() % 300), ' ');
    for (char& c : junk) c = "(()) ?-:ab;\n\t\x01\xff"[rng() % 16];
    Outcome outcome;
    try_one(junk, nullptr, "junk " + std::to_string(k), outcome);
  }
  // Very long lines, many siblings, huge symbols: fine or bad input, and fast.
  const std::vector<std::string> shapes = {
      "(define (domain d) (:predicates " + std::string(100000, ' ') + "(p)))",
      "(define (domain d) (:predicates " +
          [] {
            std::string s;
            for (int i = 0; i < 20000; ++i) s += fmt::format("(p{} ?x)", i);
            return s;
          }() +
          "))",
      "(define (domain " + std::string(1 << 20, 'x') + "))",
      std::string(300000, ')'),
      std::string(300000, '('),
      "(define (domain d)" + std::string(100000, '\n') + ")",
  };
  for (const auto& s : shapes) {
    Outcome outcome;
    try_one(s, nullptr, s.substr(0, 40), outcome);
  }
}
