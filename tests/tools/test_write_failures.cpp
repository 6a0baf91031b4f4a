// Outputs that cannot be written: a full disk (a file-size limit, so that write() fails as it does
// when the disk fills) and a read-only output folder (the run drops to the user `nobody` when the
// tests run as root, who may write anywhere). Each gives one line `error: FILE: what (hint)` and
// exit 2, and what an earlier run wrote there is left whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "support/run.h"

namespace {

namespace fs = std::filesystem;

const std::string kRock = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl";

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// Progress lines come first on stderr; the error is the last line, and the only one.
std::string last_line(const std::string& s) {
  const std::string t = s.substr(0, s.find_last_not_of('\n') + 1);
  return t.substr(t.find_last_of('\n') + 1);
}

int errors(const std::string& s) {
  int n = 0;
  for (size_t at = s.find("error:"); at != std::string::npos; at = s.find("error:", at + 1)) ++n;
  return n;
}

// Files in a folder, recursively, with their bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      m[fs::relative(e.path(), dir).string()] = testshapes::slurp(e.path().string());
  return m;
}

// A folder others may enter, as the unprivileged run needs for its inputs.
void open_to_all(const fs::path& p) {
  fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                         fs::perms::others_read | fs::perms::others_exec);
}

void read_only(const fs::path& p) {
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                         fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
}

const char* kScenario = R"({"duration_s": 0.02, "time_step_s": 1e-5,
  "contact": {"normal": "linear", "kn_N_m": 1e5, "damping_ratio": 0.1},
  "walls": [{"type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1]}],
  "bodies": [{"spheres_m": [[0, 0, 0, 0.01]], "density_kg_m3": 2610, "position_m": [0, 0, 0.05]}],
  "output": {"interval_s": 1e-5}})";

testshapes::RunLimits full_disk(long long bytes) {
  testshapes::RunLimits l;
  l.file_size_bytes = bytes;
  return l;
}

}  // namespace

TEST(WriteFailures, ALibraryBuildOnAFullDiskNamesTheFileAndKeepsTheEarlierLibrary) {
  testshapes::TempDir d;
  const std::string lib = d.file("library.json");
  ASSERT_EQ(
      testshapes::run_rockclump("library build '" + kRock + "' -n 10 -o '" + lib + "'").exit_code,
      0);
  const auto before = contents(d.path());
  const auto r = testshapes::run_rockclump_limited(
      {"library", "build", kRock, "-n", "10", "-o", lib}, full_disk(2048));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(last_line(r.err), "error: " + lib +
                                  ": cannot be written: File too large (is the disk full? "
                                  "earlier outputs are intact)");
  EXPECT_EQ(errors(r.err), 1) << r.err;
  EXPECT_EQ(contents(d.path()), before) << "the earlier library, and no temporary file";
}

TEST(WriteFailures, ASimulationOnAFullDiskStopsWithTheFileKeepsTheEarlierRunAndCanResume) {
  testshapes::TempDir d;
  const std::string s = d.write("drop.json", kScenario), out = d.file("out");
  ASSERT_EQ(testshapes::run_rockclump("simulate '" + s + "' -o '" + out + "'").exit_code, 0);
  const std::string earlier = testshapes::slurp(out + "/bodies.csv");
  ASSERT_GT(earlier.size(), 100000u) << "the limit below must strike mid-run";
  const auto r = testshapes::run_rockclump_limited({"simulate", s, "-o", out}, full_disk(50000));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: " + out +
                            "/bodies.csv.partial: cannot be written: File too large "
                            "(is the disk full?",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(testshapes::slurp(out + "/bodies.csv"), earlier) << "the earlier run is whole";
  // Room again: the run goes on from its last checkpoint and ends as the earlier run did.
  const auto resumed = testshapes::run_rockclump("simulate '" + s + "' -o '" + out +
                                                 "' --resume '" + out + "/checkpoint.bin'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(testshapes::slurp(out + "/bodies.csv"), earlier);
}

TEST(WriteFailures, TheMainJobOnAFullDiskStopsAtTheFileAndKeepsTheStagesBefore) {
  testshapes::TempDir d;
  fs::create_directories(d.path() / "scans");
  fs::copy_file(kRock, d.path() / "scans" / "rock.stl");
  const std::string out = d.file("out");
  // The scan's inspection (a few hundred bytes) fits; its library (three fits) does not.
  const auto r = testshapes::run_rockclump_limited(
      {"run", (d.path() / "scans").string(), "-o", out, "--quick"}, full_disk(4096));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: " + out +
                       "/library.json: cannot be written: File too large (is the disk full? "
                       "earlier outputs are intact)\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(errors(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(out + "/library.json"));
  const auto inspect = nlohmann::json::parse(testshapes::slurp(out + "/inspect.json"));
  ASSERT_EQ(inspect.size(), 1u);
  EXPECT_GT(inspect[0]["volume_m3"].get<double>(), 0);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(WriteFailures, AReadOnlyOutputFolderIsRefusedAndWhatItHoldsIsUntouched) {
  testshapes::TempDir d;
  open_to_all(d.path());
  fs::create_directories(d.path() / "scans");
  open_to_all(d.path() / "scans");
  fs::copy_file(kRock, d.path() / "scans" / "rock.stl");
  const std::string s = d.write("drop.json", kScenario);
  const fs::path ro = d.path() / "readonly";
  fs::create_directories(ro);
  std::ofstream(ro / "earlier.json") << "{\"from\": \"an earlier run\"}\n";
  read_only(ro);
  const auto before = contents(ro);
  testshapes::RunLimits nobody;
  nobody.unprivileged = true;

  const auto run = testshapes::run_rockclump_limited(
      {"run", (d.path() / "scans").string(), "-o", ro.string(), "--quick"}, nobody);
  if (run.exit_code == 127)
    GTEST_SKIP() << "the user nobody cannot reach the binary from this checkout's folder";
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.err, "error: " + ro.string() +
                         ": cannot create the output folder: Permission denied (check "
                         "permissions)\n");

  const auto sim =
      testshapes::run_rockclump_limited({"simulate", s, "-o", (ro / "sim").string()}, nobody);
  EXPECT_EQ(sim.exit_code, 2) << sim.err;
  EXPECT_EQ(lines(sim.err), 1) << sim.err;
  EXPECT_EQ(sim.err.rfind("error: " + (ro / "sim").string() +
                              ": cannot create the output folder: Permission denied",
                          0),
            0u)
      << sim.err;

  const std::string lib = (ro / "library.json").string();
  const auto build =
      testshapes::run_rockclump_limited({"library", "build", kRock, "-n", "10", "-o", lib}, nobody);
  EXPECT_EQ(build.exit_code, 2) << build.err;
  EXPECT_EQ(last_line(build.err), "error: " + lib +
                                      ": cannot be written: Permission denied (check the "
                                      "folder's permissions)");
  EXPECT_EQ(errors(build.err), 1) << build.err;
  EXPECT_EQ(contents(ro), before);
  fs::permissions(ro, fs::perms::owner_all);
}

// An output that cannot be made is refused before the work that would fill it, not after it:
// a sweep, a study or a calibration can run for hours (they used to end in a filesystem error,
// with every run lost). Folders under a plain file cannot be created; files in a folder that does
// not exist cannot be written. One line each, exit 2, and no run begins (no progress line).
TEST(WriteFailures, AnOutputThatCannotBeMadeIsRefusedBeforeAnyRunBegins) {
  testshapes::TempDir d;
  const std::string plain = d.write("plain", "a file, not a folder\n");
  const std::string lib = d.file("lib.json");
  ASSERT_EQ(
      // (10, 35 and 75 for the study, which needs them before it checks its output)
      testshapes::run_rockclump("library build '" + kRock + "' -n 3,10,35,75 -o '" + lib + "'")
          .exit_code,
      0);
  const std::string props = d.write("props.json", R"({"particle_density_kg_m3": 2610,
    "mass_model": "mesh", "spheres_per_clump": 3, "contact": {"normal": "linear",
    "kn_N_m": 6.2e5, "ks_N_m": 6.2e5, "friction": 0.9, "damping_ratio": 0.23,
    "rolling": {"model": "none"}}, "wall": {"friction": 0.6}})");
  const std::string measured = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/study/measured.json";
  const std::string folder = plain + "/out", file = d.file("missing/out.json");
  const std::string with = " --library '" + lib + "' --props '" + props + "' --particles 20 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"experiment fill" + with + "-o '" + folder + "'",
       folder + ": cannot create the output folder: Not a directory (check permissions)"},
      {"sweep fill" + with + "--vary contact.friction=0.5,0.6 -o '" + folder + "'",
       folder + ": cannot create the output folder: Not a directory (check permissions)"},
      {"study clump-accuracy --library '" + lib + "' --props '" + props + "' -o '" + folder + "'",
       folder + ": cannot create the output folder: Not a directory (check permissions)"},
      {"measure" + with + "-o '" + file + "'", file + ": cannot be written: its folder " +
                                                   d.file("missing") +
                                                   " does not exist (create it first)"},
      {"calibrate --measured '" + measured + "' --library '" + lib + "' -o '" + file + "'",
       file + ": cannot be written: its folder " + d.file("missing") +
           " does not exist (create it first)"},
      {"diagnose --measured '" + measured + "' --library '" + lib + "' -o '" + file + "'",
       file + ": cannot be written: its folder " + d.file("missing") +
           " does not exist (create it first)"},
      {"library build '" + kRock + "' -n 3 -o '" + file + "'",
       file + ": cannot be written: its folder " + d.file("missing") +
           " does not exist (create it first)"},
  };
  for (const auto& [args, msg] : cases) {
    SCOPED_TRACE(args);
    const auto r = testshapes::run_rockclump(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "error: " + msg + "\n");
  }
  EXPECT_FALSE(fs::exists(d.file("missing")));
}
