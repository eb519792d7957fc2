// Subcommand registration. Each subcommand lives in its own cmd_*.cpp,
// compiled into the grft executable, and registers an adder function:
//
//   void AddPredictCommand(CLI::App& app) { ... }
//   GRFT_REGISTER_COMMAND(AddPredictCommand, 10)
//
// The number orders the subcommands in --help. Callbacks throw grft::Error
// on bad input; main() turns that into one line on stderr and exit code 2.
#pragma once

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace grft::cli {

using CommandAdder = void (*)(CLI::App&);

/// Thrown by a command that stops on purpose with an exit status of its own
/// (130 after SIGINT/SIGTERM, what(): what was kept); main() prints
/// "grft: <what()>" on stderr and returns the status. Commands never call
/// std::exit: stack objects are unwound and main() stays the one exit.
class ExitRequest : public std::runtime_error {
 public:
  ExitRequest(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// The exit status after SIGINT/SIGTERM (128 + SIGINT, as shells report it).
inline constexpr int kInterruptedExitStatus = 130;

inline std::vector<std::pair<int, CommandAdder>>& CommandRegistry() {
  static std::vector<std::pair<int, CommandAdder>> registry;
  return registry;
}

struct CommandRegistrar {
  CommandRegistrar(CommandAdder adder, int order) { CommandRegistry().emplace_back(order, adder); }
};

}  // namespace grft::cli

#define GRFT_REGISTER_COMMAND(adder, order) \
  static const ::grft::cli::CommandRegistrar grft_registrar_##adder{&adder, order};
