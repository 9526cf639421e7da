// Helpers shared by the commands: integer shortcut options, and "did you mean" for commands and options.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/core/progress.hpp"
#include "saltation/core/suggest.hpp"

namespace saltation::cli {

std::int64_t parse_integer(const std::string& option, const std::string& what, const std::string& text,
                           std::int64_t min, std::int64_t max) {
  std::int64_t value = 0;
  const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (err != std::errc() || end != text.data() + text.size() || value < min || value > max)
    throw InputError(option + " (" + what + ") must be an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  return value;
}

std::string integer_override(const std::string& option, const std::string& key, const std::string& text,
                             std::int64_t min) {
  parse_integer(option, key, text, min);
  return key + "=" + text;
}

void add_ensemble_shortcuts(std::vector<std::string>& overrides, const std::optional<std::string>& grains,
                            const std::optional<std::string>& hops, const std::optional<std::string>& seed) {
  if (grains) overrides.push_back(integer_override("--grains", "ensemble.grains", *grains, 1));
  if (hops) overrides.push_back(integer_override("--hops", "ensemble.hops", *hops, 1));
  if (seed) overrides.push_back(integer_override("--seed", "ensemble.seed", *seed, 0));
}

void add_contact_options(CLI::App& cmd, ContactLaw& contact, ContactOptions& o) {
  cmd.add_option("--restitution", contact.restitution, "restitution coefficient e, in [0, 1]")->capture_default_str();
  cmd.add_option("--friction", o.friction, "friction coefficient f, >= 0 (default 0)");
  cmd.add_option("--friction-law", o.law, "friction law: paper (eqs 8, 11, 12) or coulomb")->capture_default_str();
  cmd.add_option("--e", o.old_e)->group("");  // hidden: errors naming --restitution and --friction
  cmd.add_option("--f", o.old_f)->group("");
}

void apply_contact_options(const ContactOptions& o, ContactLaw& contact) {
  if (!o.old_e.empty()) throw InputError("--e was renamed --restitution (as the scene keys bed.restitution, grain_collisions.restitution)");
  if (!o.old_f.empty()) throw InputError("--f was renamed --friction (as the scene keys bed.friction, grain_collisions.friction)");
  if (!o.friction.empty()) {
    char* end = nullptr;
    contact.friction = std::strtod(o.friction.c_str(), &end);
    if (end != o.friction.c_str() + o.friction.size() || std::isnan(contact.friction))
      throw InputError("--friction is the friction coefficient, a number >= 0, got '" + o.friction +
                       "'; the friction law is --friction-law paper|coulomb");
  }
  contact.law = parse_friction_law(o.law, "--friction-law");
}

namespace {
// "-o", "--restitution" or "scene": CLI11's get_name() is empty for a hidden option such as --e.
std::string option_label(const CLI::Option& option) {
  if (!option.get_snames().empty()) return "-" + option.get_snames().front();
  if (!option.get_lnames().empty()) return "--" + option.get_lnames().front();
  return option.get_name(true);
}
}  // namespace

void reject_empty_values(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({}))
    for (CLI::Option* option : sub->get_options()) {
      if (option->get_type_size() == 0) continue;  // a flag takes no value
      const std::string label = option_label(*option);
      // An InputError, not a validation message: CLI11 would prefix the (empty) name of a hidden option.
      // transform() puts it first, before a range check that would answer "Value  not in range".
      // A value that looks like an option ("-o --json") is one forgotten: refused, not taken as a name.
      option->transform(CLI::Validator([label](std::string& value) {
        if (value.empty()) throw InputError(label + ": the value is empty");
        if (value.size() > 1 && value[0] == '-' && (value[1] == '-' || std::isalpha(static_cast<unsigned char>(value[1]))))
          throw InputError(label + ": expected a value, got the option '" + value + "' (a file of that name: ./" +
                           value + ")");
        return std::string();
      }, ""));
    }
}

void check_stdout() {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  int error = errno;
  if (flushed && std::cout && !std::ferror(stdout)) return;
  if (interrupt_requested()) throw Interrupted();  // SIGPIPE: the reader (head) closed the pipe
  // stdio drops the errno of a write that failed while its buffer filled: a newline after the cut output
  // fails the same way and names the reason.
  if (error == 0 && ::write(STDOUT_FILENO, "\n", 1) < 0) error = errno;
  std::clearerr(stdout);
  std::cout.clear();
  throw saltation::IoError(std::string("cannot write to standard output") +
                           (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "saltation: warning: " << w << "\n";
}

std::optional<std::string> unknown_command(const CLI::App& app, const std::string& name) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == name) return std::nullopt;
    names.push_back(sub->get_name());
  }
  if (const auto best = nearest_name(name, names)) return "unknown command '" + name + "'; did you mean '" + *best + "'?";
  return "unknown command '" + name + "'; the commands are " + join_names(names);
}

namespace {
// The visible option names of `app`: "--grains", "-o", "--output", ...
std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_group().empty() || option->get_positional()) continue;  // hidden (--e, --f) or positional
    for (const std::string& s : option->get_snames()) names.push_back("-" + s);
    for (const std::string& l : option->get_lnames()) names.push_back("--" + l);
  }
  return names;
}

bool looks_like_option(const std::string& arg) {
  return arg.size() > 1 && arg[0] == '-' && (std::isalpha(static_cast<unsigned char>(arg[1])) || arg[1] == '-');
}
}  // namespace

std::optional<std::string> unknown_option(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* command = &app;
  int first = 1;
  if (argc > 1 && !looks_like_option(argv[1])) {
    if (unknown_command(app, argv[1])) return std::nullopt;
    command = app.get_subcommand(argv[1]);
    first = 2;
  }
  const std::vector<std::string> names = option_names(*command);
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (!looks_like_option(arg)) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    if (const CLI::Option* known = command->get_option_no_throw(name); known && !known->get_group().empty()) continue;
    const std::string where = command == &app ? "saltation" : "saltation " + command->get_name();
    if (const auto best = nearest_name(name, names)) return "unknown option '" + name + "'; did you mean '" + *best + "'?";
    return "unknown option '" + name + "' of " + where + "; its options are " + join_names(names);
  }
  return std::nullopt;
}

void add_help_command(CLI::App& app) {
  auto command = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("help", "Print the help of saltation, or of one command (as COMMAND --help)");
  cmd->add_option("command", *command, "the command to explain (default: every command, as saltation --help)");
  cmd->callback([&app, command] {
    if (command->empty()) {
      std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
      return;
    }
    if (const std::optional<std::string> unknown = unknown_command(app, *command)) throw InputError(*unknown);
    const CLI::App* sub = app.get_subcommand(*command);
    std::cout << sub->get_formatter()->make_help(sub, app.get_name() + " " + sub->get_name(), CLI::AppFormatMode::Normal);
  });
}

}  // namespace saltation::cli
