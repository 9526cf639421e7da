#pragma once
// Each subcommand registers its options and a callback that calls the library.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "saltation/physics/collision.hpp"

namespace saltation::cli {

void add_collide_command(CLI::App& app);
void add_bed_command(CLI::App& app);
void add_splash_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_trajectory_command(CLI::App& app);
void add_schema_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
// saltation help [COMMAND]: prints what --help prints. Register it last: it lists the other commands.
void add_help_command(CLI::App& app);

// The integer `text` of `option` (`what` it sets), in [min, max]; CLI11 would silently saturate.
std::int64_t parse_integer(const std::string& option, const std::string& what, const std::string& text,
                           std::int64_t min, std::int64_t max = std::numeric_limits<std::int64_t>::max());
// "key=text" for an integer shortcut option (--seed S: ensemble.seed=S), checked by parse_integer.
std::string integer_override(const std::string& option, const std::string& key, const std::string& text,
                             std::int64_t min);

// --grains, --hops and --seed of run and sweep appended to `overrides` as ensemble.grains=..., checked.
void add_ensemble_shortcuts(std::vector<std::string>& overrides, const std::optional<std::string>& grains,
                            const std::optional<std::string>& hops, const std::optional<std::string>& seed);

// --restitution, --friction (the coefficient) and --friction-law of collide and bed, named as the scene keys
// bed.restitution, bed.friction, bed.friction_law (and grain_collisions.*); --e and --f are errors naming --restitution and --friction.
struct ContactOptions {
  std::string friction, law = "paper", old_e, old_f;
};
void add_contact_options(CLI::App& cmd, ContactLaw& contact, ContactOptions& options);
// Stores --friction and --friction-law into `contact`; throws InputError for --e, --f or a non-number.
void apply_contact_options(const ContactOptions& options, ContactLaw& contact);

// Every option of every command that takes a value rejects an empty one ("--e: the value is empty", exit 2),
// which CLI11 would take as "not given" or as an empty string, and one that looks like an option ("-o --json":
// "--x" or "-x" with x a letter; negative numbers pass). Call after registering the commands.
void reject_empty_values(CLI::App& app);

// The whole command line of main (src/cli/main.cpp), apart so that the fuzz target (fuzz/) parses argv as
// main does: add_commands registers every command; parse_and_run parses argv, runs the command's callback and
// maps each error to its exit code (2 bad input, 3 no hops recorded, 1 anything else), printing one line.
void add_commands(CLI::App& app);
int parse_and_run(CLI::App& app, int argc, char** argv);

// Flushes stdout; IoError "cannot write to standard output: <strerror>" when a write failed (a full disk, a
// closed pipe with SIGPIPE ignored), so that a cut output never exits 0.
void check_stdout();

// Each on its own stderr line, prefixed "saltation: warning: ".
void print_warnings(const std::vector<std::string>& warnings);

// nullopt for a command of `app`; else "unknown command 'rnu'; did you mean 'run'?" (within 2 edits) or
// "unknown command 'x'; the commands are ...".
std::optional<std::string> unknown_command(const CLI::App& app, const std::string& name);
// The first option of argv that its command does not have: "unknown option '--grain'; did you mean '--grains'?"
// (within 2 edits), or "unknown option '--x' of saltation run; its options are ..."; nullopt when none.
std::optional<std::string> unknown_option(const CLI::App& app, int argc, const char* const* argv);

// --help without type names, with every default: "--grains N  ... (default: ...)". Call before adding commands.
void use_help_formatter(CLI::App& app);

}  // namespace saltation::cli
