// Internal to the CLI: the exit codes of every command, and the registry through which
// each command adds itself (name, help, options, the callback that runs it). main.cpp only
// parses and runs what the registry holds; a new command is one register_* function in its
// own file and one line in commands.cpp (copy risk_command.cpp: the smallest).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace railquake::cli {

// The exit status of every command (README "Exit status").
inline constexpr int kExitOk = 0;        // done; a derailment is a result, not an error
inline constexpr int kExitFailure = 1;   // a solver or a case failed, or the results could not be written
inline constexpr int kExitBadInput = 2;  // a bad file or command line, with file:line:col and the rule

class CommandRegistry {
 public:
  explicit CommandRegistry(CLI::App& app) : app_(app) {}

  // A top-level command; the caller adds its options (and any nested subcommands) to the
  // returned app, and `run` is called when it is the one parsed.
  CLI::App* add(const std::string& name, const std::string& help, std::function<int()> run) {
    CLI::App* sub = app_.add_subcommand(name, help);
    commands_.push_back({sub, std::move(run)});
    return sub;
  }

  // Runs the command parsed; none parsed is bad input, with the help and the list of names.
  int run_parsed() const {
    for (const auto& [sub, run] : commands_)
      if (sub->parsed()) return run();
    std::string names;
    for (const auto& c : commands_) names += (names.empty() ? "" : ", ") + c.first->get_name();
    std::cerr << app_.help() << "railquake: error: a command is required (" << names << ")\n";
    return kExitBadInput;
  }

 private:
  CLI::App& app_;
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands_;
};

// Each command's registration (in its own file), and all of them in the order of --help.
void register_run_command(CommandRegistry& r);
void register_shake_table_command(CommandRegistry& r);
void register_motion_command(CommandRegistry& r);
void register_structure_commands(CommandRegistry& r);  // line, section, line-response
void register_fit_command(CommandRegistry& r);
void register_coupled_command(CommandRegistry& r);
void register_study_commands(CommandRegistry& r);      // study, fragility
void register_risk_command(CommandRegistry& r);
void register_commands(CommandRegistry& r);

}  // namespace railquake::cli
