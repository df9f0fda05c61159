// `mars repair`: owned by the issue that builds it; until then it refuses to run.
#include "cli/commands.h"
#include "core/error.h"

namespace mars::cli {

void setup_repair(CLI::App& app, ExitCode& /*result*/) {
  auto* sub = app.add_subcommand("repair", "(not built yet)");
  sub->allow_extras();
  sub->callback([] { throw UnsupportedError("'mars repair' is not built yet"); });
}

}  // namespace mars::cli
