// Each subcommand registers itself on the CLI11 app and returns a runner.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <limits>

namespace rockclump_cli {

using Runner = std::function<int()>;

// A seed option's range: 0 to 2^63 - 1 (a negative one would wrap in the unsigned seed).
inline CLI::Range seed_range() {
  return CLI::Range(int64_t(0), std::numeric_limits<int64_t>::max());
}

Runner add_inspect(CLI::App& app);
Runner add_make_rocks(CLI::App& app);
Runner add_fit(CLI::App& app);
Runner add_simulate(CLI::App& app);
Runner add_library(CLI::App& app);
Runner add_experiment(CLI::App& app);
Runner add_sweep(CLI::App& app);
Runner add_study(CLI::App& app);
Runner add_measure(CLI::App& app);
Runner add_calibrate(CLI::App& app);
Runner add_diagnose(CLI::App& app);
Runner add_run(CLI::App& app);

}  // namespace rockclump_cli
