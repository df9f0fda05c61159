// `mars show ts.json --format dot|text`: T' drawn as the paper's Fig. 3 (Graphviz dot) or
// listed as text.
#include <fmt/format.h>

#include "cli/commands.h"
#include "core/file_io.h"
#include "reactive/tprime/render.h"
#include "reactive/tprime/ts_file.h"

namespace mars::cli {
namespace {

struct ShowCommand {
  std::string ts_path;
  std::string format = "dot";
  std::string output = "-";
  reactive::RenderOptions options;
};

void run_show(const ShowCommand& cmd) {
  const reactive::TransitionSystem ts = reactive::read_ts_file(cmd.ts_path);
  const std::string text = cmd.format == "dot" ? reactive::render_dot(ts, cmd.options)
                                               : reactive::render_text(ts, cmd.options);
  if (cmd.output == "-")
    fmt::print("{}", text);
  else
    write_file_atomically(cmd.output, text);
}

}  // namespace

void setup_show(CLI::App& app, ExitCode& /*result*/) {
  auto cmd = std::make_shared<ShowCommand>();
  auto* sub = app.add_subcommand("show", "Draw T' (the paper's Fig. 3) as Graphviz dot or text");
  sub->add_option("ts", cmd->ts_path, "ts.json written by `mars extend`")->required();
  sub->add_option("--format", cmd->format, "dot or text")
      ->check(CLI::IsMember({"dot", "text"}))
      ->default_str("dot");
  sub->add_option("--max-states", cmd->options.max_states,
                  "Draw the plan states and at most this many states in all (default 60)");
  sub->add_option("-o,--output", cmd->output, "Write here instead of stdout");
  sub->footer("Example: mars show ts.json | dot -Tsvg -o ts.svg");
  sub->callback([cmd] { run_show(*cmd); });
}

}  // namespace mars::cli
