// The subcommands of `mars`, one file each (cmd_<name>.cpp): a `setup_<name>` adds the
// subcommand and its options to the app; when it runs, it stores its exit code in `result`.
// Failures are thrown as mars::Error and turned into exit codes by main.
#pragma once

#include <CLI/CLI.hpp>

#include "core/exit_code.h"

namespace mars::cli {

void setup_check(CLI::App& app, ExitCode& result);
void setup_translate(CLI::App& app, ExitCode& result);
void setup_plan(CLI::App& app, ExitCode& result);
void setup_validate(CLI::App& app, ExitCode& result);
void setup_extend(CLI::App& app, ExitCode& result);
void setup_repair(CLI::App& app, ExitCode& result);
void setup_show(CLI::App& app, ExitCode& result);

}  // namespace mars::cli
