#include "cli/json_lines.h"

#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/progress.h"

namespace mars::cli {

ExitCode serve_json_lines(const std::string& command, const std::string& what,
                          const std::function<nlohmann::json(const std::string& line,
                                                             const std::string& where)>& answer) {
  std::string line;
  long long number = 0, answered = 0, failed = 0;
  while (std::getline(std::cin, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("stdin line {}", number);
    nlohmann::json out;
    try {
      out = answer(line, where);
      ++answered;
    } catch (const Error& e) {
      out = {{"status", "error"},
             {"line", number},
             {"exit_code", static_cast<int>(e.code())},
             {"error", e.what()}};
      ++failed;
    }
    fmt::print("{}\n", out.dump());
    std::fflush(stdout);
  }
  progress("{} --stream: {} {} answered, {} lines refused", command, answered, what, failed);
  return ExitCode::Success;
}

}  // namespace mars::cli
