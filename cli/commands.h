// The subcommands of `mars`, one file each (cmd_<name>.cpp): a `setup_<name>` adds the
// subcommand and its options to the app; when it runs, it stores its exit code in `result`.
// Failures are thrown as mars::Error and turned into exit codes by main.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "core/exit_code.h"
#include "core/limits.h"

namespace mars::reactive {
struct AgentSpec;
}

namespace mars::cli {

void setup_check(CLI::App& app, ExitCode& result);
void setup_translate(CLI::App& app, ExitCode& result);
void setup_plan(CLI::App& app, ExitCode& result);
void setup_validate(CLI::App& app, ExitCode& result);
void setup_extend(CLI::App& app, ExitCode& result);
void setup_repair(CLI::App& app, ExitCode& result);
void setup_show(CLI::App& app, ExitCode& result);
void setup_agents(CLI::App& app, ExitCode& result);
void setup_assist(CLI::App& app, ExitCode& result);
void setup_simulate(CLI::App& app, ExitCode& result);
void setup_run(CLI::App& app, ExitCode& result);
void setup_agent(CLI::App& app, ExitCode& result);

// --agents and --agent-type, shared by `mars agents`, `mars plan` and the parties.
void add_agent_options(CLI::App& sub, reactive::AgentSpec& spec);

// The error for a command line without a known command word (`mars`, `mars frob`), listing
// the commands; nullopt when the first word is a command or --help/--version is asked.
std::optional<std::string> check_command_word(const CLI::App& app, int argc, char** argv);

// The man page (troff) and a bash completion script for `app`, from its options
// (cli/help_export.cpp).
std::string man_page(const CLI::App& app, const std::string& version);
std::string bash_completion(const CLI::App& app);

// The limits of --time-limit and --memory-limit as given ("" = none); with a memory limit
// the address space is capped too, so an overshooting allocation is exit 22, not a kill.
ResourceLimits limits_from_options(const std::string& time_limit, const std::string& memory_limit);

// A CLI11 check for a whole number at least `min`, saying so in plain numbers (CLI11's own
// PositiveNumber prints a range up to 1.8e308 with 300 digits).
CLI::Validator at_least(long long min);

}  // namespace mars::cli
