// The man page and the bash completion, written from the command line's own definition
// (the options and texts every setup_<name> registers), so they list every option that
// exists and nothing else. The build runs `mars --export-man` and `mars --export-bash-completion`
// (cli/CMakeLists.txt); `cmake --install` installs what they print.
#include <fmt/format.h>

#include "cli/commands.h"

namespace mars::cli {
namespace {

std::vector<const CLI::App*> commands(const CLI::App& app) {
  std::vector<const CLI::App*> out;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    out.push_back(sub);
  return out;
}

std::vector<const CLI::Option*> options(const CLI::App& app) {
  std::vector<const CLI::Option*> out;
  for (const CLI::Option* opt : app.get_options([](const CLI::Option*) { return true; }))
    if (!opt->get_group().empty()) out.push_back(opt);  // the empty group is hidden
  return out;
}

// Text for troff: backslashes escaped, a line starting with '.' or '\'' kept as text.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
    line_start = c == '\n';
  }
  return out;
}

std::string option_names(const CLI::Option& opt) {
  std::vector<std::string> names;
  for (const std::string& s : opt.get_snames()) names.push_back("-" + s);
  for (const std::string& l : opt.get_lnames()) names.push_back("--" + l);
  std::string out = fmt::format("{}", fmt::join(names, ", "));
  if (opt.get_expected_max() != 0 && !opt.get_type_name().empty()) out += " " + opt.get_type_name();
  return out;
}

std::string synopsis(const CLI::App& command) {
  std::string out = "mars " + command.get_name() + " [options]";
  for (const CLI::Option* opt : options(command)) {
    if (!opt->get_positional()) continue;
    const std::string name = opt->get_name(true);
    out += opt->get_required() ? " " + name : " [" + name + "]";
  }
  return out;
}

void add_options(std::string& out, const CLI::App& app) {
  for (const CLI::Option* opt : options(app)) {
    out += ".TP\n";
    out += opt->get_positional() ? fmt::format(".I {}\n", roff(opt->get_name(true)))
                                 : fmt::format(".B {}\n", roff(option_names(*opt)));
    out += roff(opt->get_description()) + "\n";
  }
}

}  // namespace

std::string man_page(const CLI::App& app, const std::string& version) {
  std::string out;
  out += fmt::format(".TH MARS 1 \"\" \"{}\" \"User Commands\"\n", roff(version));
  out += ".SH NAME\nmars \\- planning, and repairing plans while they run\n";
  out += ".SH SYNOPSIS\n.B mars\n[\\-q|\\-v] COMMAND [options] [arguments]\n";
  out += ".SH DESCRIPTION\n" + roff(app.get_description()) + "\n";
  out +=
      ".PP\nThe Mars rover example of the README is installed in share/mars/domains and "
      "share/mars/problems.\n";
  out += ".SH GLOBAL OPTIONS\n";
  add_options(out, app);
  out += ".SH COMMANDS\n";
  for (const CLI::App* command : commands(app)) {
    out += fmt::format(".SS {}\n", roff(synopsis(*command)));
    out += roff(command->get_description()) + "\n";
    add_options(out, *command);
    if (!command->get_footer().empty())
      out += ".PP\n.nf\n" + roff(command->get_footer()) + "\n.fi\n";
  }
  out += ".SH EXIT STATUS\n.nf\n" + roff(app.get_footer()) + "\n.fi\n";
  out += ".SH SEE ALSO\nThe README and docs/ of the mars sources.\n";
  return out;
}

std::string bash_completion(const CLI::App& app) {
  std::string cases;
  std::vector<std::string> names;
  for (const CLI::App* command : commands(app)) {
    names.push_back(command->get_name());
    std::vector<std::string> flags;
    for (const CLI::Option* opt : options(*command)) {
      for (const std::string& s : opt->get_snames()) flags.push_back("-" + s);
      for (const std::string& l : opt->get_lnames()) flags.push_back("--" + l);
    }
    cases += fmt::format("    {}) opts=\"{}\" ;;\n", command->get_name(), fmt::join(flags, " "));
  }
  std::vector<std::string> global;
  for (const CLI::Option* opt : options(app)) {
    for (const std::string& s : opt->get_snames()) global.push_back("-" + s);
    for (const std::string& l : opt->get_lnames()) global.push_back("--" + l);
  }
  return fmt::format(
      "# bash completion for mars (written by `mars --export-bash-completion`)\n"
      "_mars() {{\n"
      "  local cur=${{COMP_WORDS[COMP_CWORD]}} command= opts= i\n"
      "  for ((i = 1; i < COMP_CWORD; ++i)); do\n"
      "    case ${{COMP_WORDS[i]}} in -*) ;; *) command=${{COMP_WORDS[i]}}; break ;; esac\n"
      "  done\n"
      "  if [[ -z $command ]]; then\n"
      "    COMPREPLY=($(compgen -W \"{} {}\" -- \"$cur\"))\n"
      "    return\n"
      "  fi\n"
      "  case $command in\n"
      "{}"
      "  esac\n"
      "  if [[ $cur == -* ]]; then\n"
      "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
      "  else\n"
      "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
      "  fi\n"
      "}}\n"
      "complete -o filenames -F _mars mars\n",
      fmt::join(names, " "), fmt::join(global, " "), cases);
}

}  // namespace mars::cli
