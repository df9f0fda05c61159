// What every command shares on the command line: the command word and number checks.
#include <fmt/format.h>

#include <charconv>
#include <string_view>

#include "cli/commands.h"

namespace mars::cli {

std::optional<std::string> check_command_word(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  const std::string list = fmt::format("{}", fmt::join(names, ", "));
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "-h" || word == "--help" || word == "--version") return std::nullopt;
    if (!word.empty() && word[0] == '-') continue;  // -q, -v: the only global options
    for (const std::string& name : names)
      if (word == name) return std::nullopt;
    return fmt::format("unknown command '{}'; the commands are: {} (mars --help describes them)",
                       word, list);
  }
  return fmt::format("give a command: {} (mars --help describes them)", list);
}

CLI::Validator at_least(long long min) {
  return CLI::Validator(
      [min](std::string& input) -> std::string {
        long long value = 0;
        const char* end = input.data() + input.size();
        const auto [ptr, ec] = std::from_chars(input.data(), end, value);
        if (ec != std::errc() || ptr != end || value < min)
          return fmt::format("'{}' is not a whole number >= {}", input, min);
        return {};
      },
      fmt::format("INT>={}", min));
}

ResourceLimits limits_from_options(const std::string& time_limit, const std::string& memory_limit) {
  std::optional<double> seconds;
  std::optional<std::size_t> bytes;
  if (!time_limit.empty()) seconds = parse_duration_seconds(time_limit);
  if (!memory_limit.empty()) bytes = parse_memory_bytes(memory_limit);
  ResourceLimits limits(seconds, bytes);
  if (bytes) limits.install_address_space_cap();
  return limits;
}

}  // namespace mars::cli
