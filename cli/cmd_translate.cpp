// `mars translate`: owned by the issue that builds it; until then it refuses to run.
#include "cli/commands.h"
#include "core/error.h"

namespace mars::cli {

void setup_translate(CLI::App& app, ExitCode& /*result*/) {
  auto* sub = app.add_subcommand("translate", "(not built yet)");
  sub->allow_extras();
  sub->callback([] { throw UnsupportedError("'mars translate' is not built yet"); });
}

}  // namespace mars::cli
