// Sub-commands of the isoz program.
//
// Each command lives in its own cmd_*.cpp and registers itself with
// addXxxCommand(registry): it adds a CLI11 sub-app with its options and the
// function that runs it once the command line is parsed.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace isoz::cli {

// Thrown for a user error (bad option combination, unreadable file ...):
// main prints "isoz: error: <message>" and exits with status 1.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CommandRegistry {
 public:
  explicit CommandRegistry(CLI::App& app) : app_(app) {}
  CLI::App& app() { return app_; }
  // Adds a sub-command; `run` returns the exit status.
  CLI::App* add(const std::string& name, const std::string& description, std::function<int()> run) {
    CLI::App* sub = app_.add_subcommand(name, description);
    commands_.emplace_back(sub, std::move(run));
    return sub;
  }
  // Runs the parsed sub-command; -1 if none was given.
  int runParsed() const {
    for (const auto& c : commands_)
      if (c.first->parsed()) return c.second();
    return -1;
  }

 private:
  CLI::App& app_;
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands_;
};

void addEncodeCommand(CommandRegistry& registry);
void addInfoCommand(CommandRegistry& registry);
void addDecodeCommand(CommandRegistry& registry);
void addStatsCommand(CommandRegistry& registry);
void addDistanceCommand(CommandRegistry& registry);
void addRdCommand(CommandRegistry& registry);
void addRenderCommand(CommandRegistry& registry);

}  // namespace isoz::cli
