// `mars plan`: owned by the issue that builds it; until then it refuses to run.
#include "cli/commands.h"
#include "core/error.h"

namespace mars::cli {

void setup_plan(CLI::App& app, ExitCode& /*result*/) {
  auto* sub = app.add_subcommand("plan", "(not built yet)");
  sub->allow_extras();
  sub->callback([] { throw UnsupportedError("'mars plan' is not built yet"); });
}

}  // namespace mars::cli
