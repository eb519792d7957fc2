// grft: one binary, git-style subcommands. Exit codes: 0 success, 2 bad
// input (one line on stderr naming what is wrong and where), 1 other
// failures.
#include <cstdio>
#include <exception>
#include <algorithm>
#include <iostream>

#include "commands.hpp"
#include "grft/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grft: resistive forces and sand-swimming in dry granular media"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "grft " GRFT_VERSION);
  auto registry = grft::cli::CommandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& entry : registry) entry.second(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "grft: error: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const grft::Error& e) {
    std::cerr << "grft: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grft: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
