// rockclump: laser-scanned rock meshes to multi-sphere clumps and DEM bulk tests.
#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rockclump: scanned rocks to multi-sphere clumps, DEM bulk tests and calibration"};
  app.require_subcommand(1);
  std::map<CLI::App*, rockclump_cli::Runner> runners;
  auto reg = [&](rockclump_cli::Runner (*add)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    rockclump_cli::Runner r = add(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) runners[subs.back()] = r;
  };
  reg(rockclump_cli::add_inspect);
  reg(rockclump_cli::add_make_rocks);
  reg(rockclump_cli::add_fit);
  reg(rockclump_cli::add_simulate);
  reg(rockclump_cli::add_library);
  reg(rockclump_cli::add_experiment);
  reg(rockclump_cli::add_sweep);
  reg(rockclump_cli::add_study);
  reg(rockclump_cli::add_measure);
  reg(rockclump_cli::add_calibrate);
  reg(rockclump_cli::add_diagnose);
  reg(rockclump_cli::add_run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and the like print what was asked for; a command line that does not parse gets
    // one line, as every other bad input does (CLI11's own exit printed two, without "error:").
    if (e.get_exit_code() == 0) return app.exit(e);
    std::string command = "rockclump";
    for (const CLI::App* at = &app; at;) {  // down the parsed subcommands: "library build"
      const CLI::App* next = nullptr;
      for (const CLI::App* sub : at->get_subcommands({}))
        if (sub->parsed()) next = sub;
      if (next) command += " " + next->get_name();
      at = next;
    }
    std::string what = e.what();
    if (command == "rockclump" && argc > 1 && argv[1][0] != '-')
      what = std::string("unknown command '") + argv[1] + "'";
    std::cerr << "error: " << command << ": " << what << " (" << command << " --help lists the "
              << (command == "rockclump" ? "commands" : "options") << ")\n";
    return rockclump_cli::kExitBadInput;
  }
  for (auto& [sub, run] : runners)
    if (sub->parsed()) {
      try {
        return run();
      } catch (const clumplib::WriteError& e) {
        // A full disk or a read-only folder, wherever it struck: the file, what and a hint.
        rockclump_cli::print_located_error(e.what(), e.hint());
        return rockclump_cli::kExitBadInput;
      } catch (const std::filesystem::filesystem_error& e) {
        // A folder not made or a file not moved, wherever it struck: the path first, as every
        // bad input's line has it (it printed "error: experiment: filesystem error: ...").
        std::string what = e.code().message();
        const std::string w = e.what(), tag = "filesystem error: ";
        if (w.rfind(tag, 0) == 0) what = w.substr(tag.size(), w.find(" [") - tag.size());
        rockclump_cli::print_error(e.path1().empty() ? sub->get_name() : e.path1().string(), what,
                                   "check the path and its permissions");
        return rockclump_cli::kExitBadInput;
      } catch (const std::exception& e) {
        std::cerr << "error: " << sub->get_name() << ": " << e.what() << "\n";
        return rockclump_cli::kExitBadInput;
      }
    }
  return rockclump_cli::kExitBadInput;
}
