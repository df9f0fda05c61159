// Reads the expectations of tests/data/bad/ (shared by the parser and the CLI tests, so
// header-only: each test folder is its own executable).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace mars::test {

struct BadFileCase {
  std::filesystem::path bad;     // under source_dir()/tests/data/bad
  std::filesystem::path domain;  // the bad file or its good partner
  std::filesystem::path problem;
  int code = 0;
  int line = 0;
  int column = 0;
  std::string message;  // a part of the message that must appear
};

// Header: "; expect CODE LINE:COL MESSAGE\n; problem|domain PARTNER\n". Throws on a
// malformed header, so a broken test file cannot pass by being skipped.
inline std::vector<BadFileCase> bad_file_cases() {
  namespace fs = std::filesystem;
  const fs::path dir = source_dir() / "tests" / "data" / "bad";
  std::vector<BadFileCase> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".pddl") continue;
    BadFileCase c;
    c.bad = entry.path();
    fs::path header_file = c.bad;
    header_file += ".expect";
    std::ifstream in(fs::exists(header_file) ? header_file : c.bad, std::ios::binary);
    std::string expect_line, partner_line;
    std::getline(in, expect_line);
    std::getline(in, partner_line);
    std::istringstream expect(expect_line);
    std::string word, where;
    expect >> word >> word >> c.code >> where;
    std::getline(expect >> std::ws, c.message);
    const auto colon = where.find(':');
    if (word != "expect" || colon == std::string::npos)
      throw std::runtime_error("bad expectation header in " + c.bad.string());
    c.line = std::stoi(where.substr(0, colon));
    c.column = std::stoi(where.substr(colon + 1));
    std::istringstream partner(partner_line);
    std::string semicolon, role, file;
    partner >> semicolon >> role >> file;
    const fs::path other = (dir / file).lexically_normal();
    if (role == "problem") {
      c.domain = c.bad;
      c.problem = other;
    } else if (role == "domain") {
      c.domain = other;
      c.problem = c.bad;
    } else {
      throw std::runtime_error("bad partner line in " + c.bad.string());
    }
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(),
            [](const BadFileCase& a, const BadFileCase& b) { return a.bad < b.bad; });
  return out;
}

}  // namespace mars::test
