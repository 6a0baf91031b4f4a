// rockclump make-rocks -o DIR [--seed S] [--count N]: the embedded default data set.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "meshio/mesh_error.h"
#include "meshio/save_mesh.h"
#include "shapefit/default_rock_set.h"

namespace rockclump_cli {

Runner add_make_rocks(CLI::App& app) {
  struct Args {
    std::string out;
    uint64_t seed = 2014;
    int count = 50;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "make-rocks", "Write the seeded default rock set (STL, mm) to the study's Table 1");
  sub->add_option("-o,--out", a->out, "output folder")->required();
  sub->add_option("--seed", a->seed, "generator seed (default 2014)")->check(seed_range());
  sub->add_option("--count", a->count, "number of rocks (default 50, as in the study)")
      ->check(CLI::Range(1, 100000));
  return [a]() {
    std::error_code ec;
    std::filesystem::create_directories(a->out, ec);
    if (ec) {
      print_error(a->out, "cannot create the folder: " + ec.message(), "check permissions");
      return kExitBadInput;
    }
    for (const auto& rock : shapefit::default_rock_set(a->seed, a->count)) {
      const std::string path = (std::filesystem::path(a->out) / (rock.name + ".stl")).string();
      try {
        meshio::save_mesh(rock.mesh, path, meshio::Unit::mm);
      } catch (const meshio::MeshError& e) {
        print_error(path, e.what(), e.hint());
        return kExitBadInput;
      }
      std::cout << path << "\n";
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
