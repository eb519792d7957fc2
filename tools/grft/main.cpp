// grft: one binary, git-style subcommands. Exit codes: 0 success, 2 bad
// input (one line on stderr naming what is wrong and where), 1 other
// failures.
#include <cstdio>
#include <cstdlib>

#include <glog/logging.h>
#include <exception>
#include <algorithm>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "grft/core/error.hpp"

int main(int argc, char** argv) {
  // Ceres logs through glog to stderr (e.g. ~100 lines for a table with one
  // absurd cell); the command reports what went wrong itself. GRFT_CERES_LOG=1
  // keeps Ceres's own messages for debugging.
  if (!std::getenv("GRFT_CERES_LOG")) FLAGS_minloglevel = google::GLOG_FATAL;
  CLI::App app{"grft: resistive forces and sand-swimming in dry granular media"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "grft " GRFT_VERSION);
  auto registry = grft::cli::CommandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& entry : registry) entry.second(app);
  // An unknown first word is a mistyped subcommand: say so (CLI11 would
  // report "A subcommand is required", or print the main help for
  // `grft frobnicate --help` and exit 0).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string allowed;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == word;
      allowed += (allowed.empty() ? "" : " | ") + sub->get_name();
    }
    if (!known) {
      std::string shown = word.substr(0, 60);
      for (char& c : shown)
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
      std::cerr << "grft: error: unknown subcommand '" << shown << "' (allowed: " << allowed
                << "; see grft --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const grft::cli::ExitRequest& e) {
    std::cerr << "grft: " << e.what() << "\n";
    return e.status();
  } catch (const CLI::ParseError& e) {
    std::cerr << "grft: error: " << grft::OneLineMessage(e.what()) << " (see --help)\n";
    return 2;
  } catch (const grft::Error& e) {
    std::cerr << "grft: error: " << grft::OneLineMessage(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grft: failure: " << grft::OneLineMessage(e.what()) << "\n";
    return 1;
  }
  // Results printed to stdout must have reached it: a full disk or a closed
  // pipe (e.g. > /dev/full) is a failure, not a success with nothing written.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "grft: error: writing the result to standard output failed\n";
    return 1;
  }
  return 0;
}
