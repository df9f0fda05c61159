// `mars`: a thin executable over the libraries. Parses the command line, runs one
// subcommand, and maps every failure onto the documented exit codes (README "Exit codes").
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>
#include <string_view>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"

#ifndef MARS_VERSION
#define MARS_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace mars;
  CLI::App app{
      "mars: planning, and repairing plans while they run.\n"
      "Plans with a built-in forward-search planner and compiles the plan into an\n"
      "extended state-transition system, so that execution failures are repaired by\n"
      "a lookup instead of replanning.",
      "mars"};
  app.set_version_flag("--version", std::string("mars ") + MARS_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  bool quiet = false;
  bool verbose_flag = false;
  app.add_flag("-q,--quiet", quiet, "Print nothing on stderr but errors");
  app.add_flag("-v,--verbose", verbose_flag, "More progress on stderr");
  app.footer(
      "Exit codes: 0 success; 1 plan not valid (validate); 10/11 unsolvable (translation/\n"
      "search); 12 no answer within the budget; 22/23/24 out of memory/time/both; 31 bad input;\n"
      "32 internal error; 34 unsupported feature; 35 a broker or an agent could not be\n"
      "reached; 36 bad command-line use.\n"
      "Run `mars <subcommand> --help` for its options and an example.");
  app.parse_complete_callback([&] {
    set_verbosity(quiet ? Verbosity::Quiet : verbose_flag ? Verbosity::Verbose : Verbosity::Normal);
  });

  ExitCode result = ExitCode::Success;
  cli::setup_check(app, result);
  cli::setup_translate(app, result);
  cli::setup_plan(app, result);
  cli::setup_validate(app, result);
  cli::setup_extend(app, result);
  cli::setup_repair(app, result);
  cli::setup_show(app, result);
  cli::setup_agents(app, result);
  cli::setup_assist(app, result);
  cli::setup_simulate(app, result);
  cli::setup_run(app, result);
  cli::setup_agent(app, result);

  // For the build: the man page and the bash completion from the options defined above.
  if (argc == 2 && std::string_view(argv[1]) == "--export-man") {
    fmt::print("{}", cli::man_page(app, std::string("mars ") + MARS_VERSION));
    return 0;
  }
  if (argc == 2 && std::string_view(argv[1]) == "--export-bash-completion") {
    fmt::print("{}", cli::bash_completion(app));
    return 0;
  }
  // CLI11 says "A subcommand is required" for `mars frob` and for `mars`: name the commands.
  if (const auto problem = cli::check_command_word(app, argc, argv)) {
    fmt::print(stderr, "{}\n", *problem);
    return to_int(ExitCode::BadUsage);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return to_int(ExitCode::BadUsage);
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return to_int(e.code());
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: out of memory\n");
    return to_int(ExitCode::OutOfMemory);
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return to_int(ExitCode::InternalError);
  }
  return to_int(result);
}
