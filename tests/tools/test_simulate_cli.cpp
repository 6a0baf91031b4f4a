// rockclump simulate: the scenario form of the issue, bad scenarios, and a run killed at random
// moments and resumed that ends exactly as an uninterrupted one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "support/run.h"

namespace {

const char* kBounce = R"({"time_step_s": 1e-6, "duration_s": 0.02, "gravity_m_s2": [0, 0, -9.81],
 "contact": {"normal": "linear", "kn_N_m": 1e5, "ks_N_m": 1e5, "friction": 0.5, "damping_ratio": 0.1},
 "walls": [{"type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5}],
 "bodies": [{"spheres_m": [[0, 0, 0, 0.01]], "density_kg_m3": 2610, "position_m": [0, 0, 0.0105],
             "velocity_m_s": [0, 0, -1], "angular_velocity_rad_s": [0, 0, 0]}],
 "output": {"interval_s": 1e-4}})";

// A small pile of clumps in a box: enough contacts for the shear history to matter on resume.
// The contact law of the small test piles.
nlohmann::json pile_contact() {
  return {{"normal", "linear"},
          {"kn_N_m", 5e4},
          {"ks_N_m", 5e4},
          {"friction", 0.5},
          {"damping_ratio", 0.3}};
}

std::string pile_scenario() {
  nlohmann::json j = {
      {"duration_s", 0.4},
      {"contact", pile_contact()},
      {"walls",
       {{{"type", "box"}, {"min_m", {0, 0, 0}}, {"max_m", {0.06, 0.06, 0.2}}, {"friction", 0.4}}}},
      {"output", {{"interval_s", 5e-3}, {"checkpoint_interval_s", 0.01}}}};
  nlohmann::json bodies = nlohmann::json::array();
  for (int k = 0; k < 24; ++k) {
    const double x = 0.012 + 0.018 * (k % 3), y = 0.012 + 0.018 * ((k / 3) % 3),
                 z = 0.015 + 0.02 * (k / 9);
    bodies.push_back({{"spheres_m", {{-0.003, 0, 0, 0.005}, {0.003, 0.001, 0, 0.004}}},
                      {"density_kg_m3", 2610},
                      {"position_m", {x + 0.001 * (k % 2), y, z}},
                      {"angular_velocity_rad_s", {0, 3.0 * (k % 5), 0}}});
  }
  j["bodies"] = bodies;
  return j.dump();
}

}  // namespace

TEST(SimulateCli, IssueScenarioWritesBodiesCsvAndSummary) {
  testshapes::TempDir d;
  const std::string s = d.write("s.json", kBounce);
  const auto r = testshapes::run_rockclump("simulate '" + s + "' -o '" + d.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = testshapes::slurp(d.file("out/bodies.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time_s,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,qw,qx,qy,qz");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 201);  // header, t = 0 and every 1e-4 s
  const auto j = nlohmann::json::parse(testshapes::slurp(d.file("out/summary.json")));
  EXPECT_EQ(j["steps"], 20000);
  EXPECT_GT(j["wall_seconds"].get<double>(), 0);
  EXPECT_GT(j["sphere_steps_per_second"].get<double>(), 0);
  // It bounced: the last row moves upward or rests above the floor.
  std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  for (int field = 0; field < 4; ++field) last = last.substr(last.find(',') + 1);  // to z_m
  EXPECT_GT(std::stod(last), 0.0105);
}

TEST(SimulateCli, BadScenariosGetOneClearErrorAndExitCodeTwo) {
  testshapes::TempDir d;
  auto edit = [&](auto f) {
    nlohmann::json j = nlohmann::json::parse(kBounce);
    f(j);
    return j.dump();
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edit([](nlohmann::json& j) { j["contact"]["kn_N_mm"] = 1; }),
       "/contact/kn_N_mm: unknown key 'kn_N_mm'"},
      {edit([](nlohmann::json& j) { j["bodies"][0]["colour"] = "red"; }),
       "/bodies/0/colour: unknown key 'colour'"},
      {edit([](nlohmann::json& j) { j["contact"]["kn_N_m"] = -1e5; }),
       "/contact/kn_N_m: 'kn_N_m' must be positive"},
      {edit([](nlohmann::json& j) {
         j["bodies"][0]["position_m"] = {0, 0, -0.5};
       }),
       "body 0 starts behind wall 0 (outside the domain)"},
      {edit([](nlohmann::json& j) { j["time_step_s"] = 1e-3; }), "is above the critical step"},
      {std::string(kBounce).replace(std::string(kBounce).find("2610"), 4, "NaN"), "not valid JSON"},
      {edit([](nlohmann::json& j) { j["contact"]["normal"] = "springy"; }),
       "unknown normal model 'springy'"},
      {edit([](nlohmann::json& j) { j.erase("duration_s"); }), "missing key 'duration_s'"},
      // Too many steps for the step count (it overflowed: no step ran, exit 0), and less than
      // one step (none ran).
      {edit([](nlohmann::json& j) { j["duration_s"] = 1e30; }),
       "/duration_s: 1e+30 s is 1e+36 steps of 1e-06 s, more than 1000000000000"},
      {edit([](nlohmann::json& j) { j["duration_s"] = 1e-7; }),
       "/duration_s: 1e-07 s is 0.1 steps of 1e-06 s, less than one"},
      {edit([](nlohmann::json& j) { j["output"]["vtk_interval_s"] = -1; }),
       "/output/vtk_interval_s: must be positive"},
      // A second ball at the first one's centre: the overlap is both radii (it was not seen,
      // and the two passed through each other).
      {edit([](nlohmann::json& j) { j["bodies"].push_back(j["bodies"][0]); }),
       "overlap of 200 % of a sphere's radius between body 0 and body 1 at t = 0 s"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].second);
    const std::string s = d.write("bad" + std::to_string(i) + ".json", cases[i].first);
    const auto r = testshapes::run_rockclump("simulate '" + s + "' -o '" +
                                             d.file("o" + std::to_string(i)) + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err.rfind("error: " + s + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(SimulateCli, RunKilledAtRandomMomentsAndResumedEndsExactlyAsAnUninterruptedRun) {
  testshapes::TempDir d;
  const std::string s = d.write("pile.json", pile_scenario());
  const auto whole = testshapes::run_rockclump("simulate '" + s + "' -o '" + d.file("whole") + "'");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto j = nlohmann::json::parse(testshapes::slurp(d.file("whole/summary.json")));
  const double seconds = j["wall_seconds"].get<double>();

  std::mt19937 rng(7);
  const std::string out = d.file("killed");
  bool started = false, finished = false;
  for (int attempt = 0; attempt < 12 && !finished; ++attempt) {
    const std::string resume =
        started && std::filesystem::exists(out + "/checkpoint.bin") ? out + "/checkpoint.bin" : "";
    const pid_t pid = fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      if (resume.empty())
        execl(ROCKCLUMP_EXE, ROCKCLUMP_EXE, "simulate", s.c_str(), "-o", out.c_str(), nullptr);
      else
        execl(ROCKCLUMP_EXE, ROCKCLUMP_EXE, "simulate", s.c_str(), "-o", out.c_str(), "--resume",
              resume.c_str(), nullptr);
      _exit(127);
    }
    started = true;
    const double frac = std::uniform_real_distribution<double>(0.1, 0.5)(rng);
    std::this_thread::sleep_for(std::chrono::duration<double>(frac * seconds + 0.05));
    ::kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (!finished) {
    const auto r = testshapes::run_rockclump("simulate '" + s + "' -o '" + out + "' --resume '" +
                                             out + "/checkpoint.bin'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(testshapes::slurp(out + "/bodies.csv"), testshapes::slurp(d.file("whole/bodies.csv")));
  for (const auto& e : std::filesystem::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// A run killed while it wrote a checkpoint or a snapshot left the write's temporary; the next
// run on the folder takes such files away (and only those) before it writes. A run on a folder
// another run holds (an flock on OUTDIR/.simulate.lock) is refused and touches nothing.
TEST(SimulateCli, TheNextRunTakesAwayTheTemporariesOfAKilledOneAndAHeldFolderIsRefused) {
  testshapes::TempDir d;
  const std::string s = d.write("bounce.json", kBounce);
  const std::string out = d.file("out");
  std::filesystem::create_directories(out + "/vtk");
  const std::string left[] = {d.write("out/checkpoint.bin.tmp.31337.2", "half a file"),
                              d.write("out/vtk/bodies_000012.vtp.tmp.31337.40", "half a file")};
  d.write("out/notes.tmp.txt", "the user's own");

  const int fd = ::open((out + "/.simulate.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto held = testshapes::run_rockclump("simulate '" + s + "' -o '" + out + "'");
  EXPECT_EQ(held.exit_code, 2);
  EXPECT_NE(held.err.find("error: " + out + ": another rockclump run is writing this folder ("),
            std::string::npos)
      << held.err;
  for (const auto& f : left) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  ::close(fd);

  const auto r = testshapes::run_rockclump("simulate '" + s + "' -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& f : left) EXPECT_FALSE(std::filesystem::exists(f)) << f;
  EXPECT_TRUE(std::filesystem::exists(out + "/notes.tmp.txt"));
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.json"));
}

TEST(SimulateCli, CheckpointOfAnotherScenarioIsRefused) {
  testshapes::TempDir d;
  const std::string a = d.write("a.json", kBounce);
  ASSERT_EQ(testshapes::run_rockclump("simulate '" + a + "' -o '" + d.file("a") + "'").exit_code,
            0);
  nlohmann::json j = nlohmann::json::parse(kBounce);
  j["duration_s"] = 0.03;
  const std::string b = d.write("b.json", j.dump());
  const auto r = testshapes::run_rockclump("simulate '" + b + "' -o '" + d.file("a") +
                                           "' --resume '" + d.file("a/checkpoint.bin") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("belongs to another scenario"), std::string::npos) << r.err;
}

TEST(SimulateCli, ResultsAreIdenticalForOneAndTwoThreads) {
  testshapes::TempDir d;
  const std::string s = d.write("pile.json", pile_scenario());
  ASSERT_EQ(testshapes::run_rockclump("simulate '" + s + "' -o '" + d.file("t1") + "' --threads 1")
                .exit_code,
            0);
  ASSERT_EQ(testshapes::run_rockclump("simulate '" + s + "' -o '" + d.file("t2") + "' --threads 2")
                .exit_code,
            0);
  EXPECT_EQ(testshapes::slurp(d.file("t1/bodies.csv")), testshapes::slurp(d.file("t2/bodies.csv")));
}

TEST(SimulateCli, ClumpsFromALibraryAreInsertedByCountInTheRegionAndSettle) {
  testshapes::TempDir d;
  const std::string rocks = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/";
  ASSERT_EQ(testshapes::run_rockclump("library build '" + rocks + "rock_01_equant.stl' '" + rocks +
                                      "rock_30_flat.stl' -n 5 -o '" + d.file("lib.json") + "'")
                .exit_code,
            0);
  nlohmann::json j = {
      {"duration_s", 0.05},
      {"contact", pile_contact()},
      {"walls",
       {{{"type", "box"}, {"min_m", {0, 0, 0}}, {"max_m", {0.3, 0.3, 0.6}}, {"friction", 0.5}}}},
      {"insert",
       {{{"library", d.file("lib.json")},
         {"spheres_per_clump", 5},
         {"mass_model", "mesh"},
         {"count", 30},
         {"region_min_m", {0, 0, 0.01}},
         {"region_max_m", {0.3, 0.3, 0.6}},
         {"seed", 3}}}},
      {"output", {{"interval_s", 0.01}}}};
  const std::string s = d.write("insert.json", j.dump());
  const auto r = testshapes::run_rockclump("simulate '" + s + "' -o '" + d.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sum = nlohmann::json::parse(testshapes::slurp(d.file("out/summary.json")));
  EXPECT_EQ(sum["bodies"], 30);
  EXPECT_EQ(sum["spheres"], 150);
  // A library without that N is a clear error naming the insert entry.
  j["insert"][0]["spheres_per_clump"] = 7;
  const std::string bad = d.write("bad.json", j.dump());
  const auto e = testshapes::run_rockclump("simulate '" + bad + "' -o '" + d.file("o2") + "'");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("/insert/0: the library has no clumps of 7 spheres"), std::string::npos)
      << e.err;
  // A library named without a folder is the one beside the scenario, as a mesh wall's file is,
  // wherever the command runs from (the test runs elsewhere).
  j["insert"][0]["spheres_per_clump"] = 5;
  j["insert"][0]["library"] = "lib.json";
  const std::string rel = d.write("relative.json", j.dump());
  const auto b = testshapes::run_rockclump("simulate '" + rel + "' -o '" + d.file("o3") + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(testshapes::slurp(d.file("o3/bodies.csv")),
            testshapes::slurp(d.file("out/bodies.csv")));
}
