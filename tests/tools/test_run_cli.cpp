// rockclump run --quick on a handful of scans (one of them broken), end to end: the report opens
// in headless Chromium, every image in it loads, every number it shows from a JSON output equals
// that output, the bad scan is reported and the rest go on, a second run skips every stage, and
// the exports for every engine are written, and a run killed at random moments resumes to the same
// outputs. One test, because the run takes minutes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "support/run.h"

namespace {

const char* kChromium = "/usr/bin/chromium";

// Headless Chromium as the machine allows it (no sandbox as root, no network).
std::string chromium(const std::string& profile, const std::string& args) {
  return std::string(kChromium) +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--user-data-dir='" +
         profile + "' " + args;
}

// RFC 4648 base64 decoded (the report inlines its images as data: URIs); "" for a character
// outside the alphabet.
std::string decode_base64(const std::string& s) {
  const std::string t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    const size_t v = t.find(c);
    if (v == std::string::npos) return "";
    acc = (acc << 6 | static_cast<uint32_t>(v)) & 0xFFFFFF;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

// What a run computed, by relative path: every JSON output without its wall-clock times (which
// no two runs share: "seconds" of a fit, "wall_seconds" of a test), every CSV without the rows of
// those times, and the VTK snapshots and exports as they are. Left out: the renders and plot
// scripts (pictures and gnuplot files, which hold the output folder's path), the page made from
// these files, the renderers' logs, the stamps, the kept runs and the test's own screenshot.
std::map<std::string, std::string> outputs(const std::filesystem::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string rel = std::filesystem::relative(e.path(), dir).string();
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || rel.rfind(".stamps", 0) == 0 || rel.rfind(".cache", 0) == 0 ||
        rel == "screenshot.png" || ext == ".png" || ext == ".gp" || ext == ".pov" ||
        ext == ".log" || ext == ".html")
      continue;
    std::string bytes = testshapes::slurp(e.path().string());
    if (ext == ".json") {
      nlohmann::json j = nlohmann::json::parse(bytes);
      std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& v) {
        if (v.is_object()) v.erase("wall_seconds"), v.erase("seconds");
        if (v.is_structured())
          for (auto& x : v) strip(x);
      };
      strip(j);
      bytes = j.dump();
    } else if (ext == ".csv") {
      std::istringstream in(bytes);
      std::string line, kept;
      while (std::getline(in, line))
        if (line.find("wall_seconds") == std::string::npos) kept += line + "\n";
      bytes = kept;
    }
    m[rel] = bytes;
  }
  return m;
}

}  // namespace

TEST(RunCli, QuickRunReportOpensInChromiumWithTheNumbersOfItsJsonAndAKilledRunResumesToThem) {
  testshapes::TempDir d;
  const std::filesystem::path scans = d.path() / "scans";
  std::filesystem::create_directories(scans);
  for (const char* f :
       {"rock_01_equant.stl", "rock_12_long.stl", "rock_25_flat.stl", "rock_40_intermediate.stl"})
    std::filesystem::copy_file(std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/" + f,
                               scans / f);
  std::filesystem::copy_file(std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/bad/open_mesh.stl",
                             scans / "open_mesh.stl");
  const std::string out = d.file("out");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      testshapes::run_rockclump("run '" + scans.string() + "' -o '" + out + "' --quick -j 2");
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;  // one bad scan, everything else done
  EXPECT_NE(r.err.find("open_mesh.stl: mesh is not closed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("0 stage failures"), std::string::npos) << r.out << r.err;
  const std::string html = testshapes::slurp(out + "/report.html");
  ASSERT_FALSE(html.empty()) << r.err;
  EXPECT_NE(html.find("open_mesh.stl"), std::string::npos) << "the bad scan is listed";
  // An inlined plot is its PNG file byte for byte (decoded here by a decoder of the test's own).
  const std::string inlined = "alt='volume error against N' src='data:image/png;base64,";
  const size_t plot_at = html.find(inlined);
  ASSERT_NE(plot_at, std::string::npos);
  const size_t b64_at = plot_at + inlined.size();
  const std::string plot_png = testshapes::slurp(out + "/volume_error.png");
  ASSERT_GT(plot_png.size(), 1000u);
  EXPECT_EQ(decode_base64(html.substr(b64_at, html.find('\'', b64_at) - b64_at)), plot_png);

  // The page in Chromium: a screenshot, and the DOM after the load event.
  ASSERT_TRUE(std::filesystem::exists(kChromium)) << "the chromium package is needed";
  const std::string url = "file://" + out + "/report.html";
  const std::string shot = out + "/screenshot.png";
  ASSERT_EQ(std::system((chromium(d.file("profile1"), "--window-size=1280,6000 --screenshot='" +
                                                          shot + "' '" + url + "' >'" +
                                                          d.file("shot.log") + "' 2>&1"))
                            .c_str()),
            0)
      << testshapes::slurp(d.file("shot.log"));
  const std::string png = testshapes::slurp(shot);
  ASSERT_GT(png.size(), 20000u) << "a blank screenshot is a few kB";
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string dom_file = d.file("dom.html");
  ASSERT_EQ(std::system((chromium(d.file("profile2"), "--virtual-time-budget=10000 --dump-dom '" +
                                                          url + "' >'" + dom_file + "' 2>'" +
                                                          d.file("dom.log") + "'"))
                            .c_str()),
            0)
      << testshapes::slurp(d.file("dom.log"));
  const std::string dom = testshapes::slurp(dom_file);
  // Every image decoded (the page's own load handler counts naturalWidth > 0).
  size_t images = 0;
  for (size_t at = html.find("<img "); at != std::string::npos; at = html.find("<img ", at + 1))
    ++images;
  EXPECT_GE(images, 12u) << "plots (volume error, sweeps, compression, hopper), four clump "
                            "pictures, two snapshots and two tunnels seen along their axis";
  EXPECT_NE(html.find("<table id='tunnels'>"), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-images-loaded=\"(\\d+)\"")))
      << dom.substr(0, 2000);
  EXPECT_EQ(std::stoul(m[1]), images);
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-images-broken=\"(\\d+)\"")));
  EXPECT_EQ(m[1], "0");

  // Every tagged number equals its JSON output to the 4 digits shown.
  const std::regex tagged("data-json=\"([a-z0-9_]+\\.json)#([^\"]*)\"[^>]*>([^<]*)<");
  std::map<std::string, nlohmann::json> files;
  std::map<std::string, int> per_file;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), tagged); it != std::sregex_iterator();
       ++it) {
    const std::string file = (*it)[1], pointer = (*it)[2], text = (*it)[3];
    if (!files.count(file))
      files[file] = nlohmann::json::parse(testshapes::slurp(out + "/" + file));
    const nlohmann::json::json_pointer p(pointer);
    ASSERT_TRUE(files[file].contains(p)) << file << "#" << pointer;
    const double want = files[file].at(p).get<double>(), shown = std::stod(text);
    EXPECT_NEAR(shown, want, 6e-4 * std::abs(want) + 1e-12) << file << "#" << pointer;
    ++per_file[file];
    if (pointer.rfind("/tunnels/", 0) == 0) ++per_file["tunnels"];
  }
  EXPECT_GE(per_file["tunnels"], 10) << "each tunnel's row of numbers";
  for (const char* f : {"calibration.json", "experiments.json", "diagnosis.json", "pictures.json"})
    EXPECT_GT(per_file[f], 0) << "no number from " << f << " in the page";
  EXPECT_GE(per_file["calibration.json"], 30) << "Tables 2 and 3 of both procedures";
  // The diagnosis's named cause is the JSON's.
  const auto dg = nlohmann::json::parse(testshapes::slurp(out + "/diagnosis.json"));
  EXPECT_NE(dom.find("<b id=\"cause\">" + dg["cause"].get<std::string>() + "</b>"),
            std::string::npos);
  // Table 1 and the volume-error table show their JSON's strings exactly.
  const auto t1 = nlohmann::json::parse(testshapes::slurp(out + "/table1.json"));
  for (auto it = t1.begin(); it != t1.end(); ++it)
    EXPECT_NE(
        html.find("<tr><td>" + it.key() + "</td><td>" + it.value()["percent"].get<std::string>() +
                  "</td><td>" + it.value()["rmin_mm"].get<std::string>() + "</td><td>" +
                  it.value()["rmax_mm"].get<std::string>() + "</td><td>" +
                  it.value()["rave_mm"].get<std::string>() + "</td>"),
        std::string::npos)
        << it.key();
  const auto ve = nlohmann::json::parse(testshapes::slurp(out + "/volume_error.json"));
  for (auto c = ve.begin(); c != ve.end(); ++c)
    for (auto n = c.value().begin(); n != c.value().end(); ++n)
      EXPECT_NE(html.find("<tr><td>" + c.key() + "</td><td>" + n.key() + "</td><td>" +
                          n.value()["volume_error_pct"].get<std::string>() + "</td>"),
                std::string::npos);
  // Every table and curve also as CSV; the exports for every engine.
  for (const char* f :
       {"table1.csv", "volume_error.csv", "table2_joint.csv", "table3_joint.csv",
        "table2_stepwise.csv", "sweeps.csv", "experiments.csv", "compression_curve.csv",
        "hopper_mass_time.csv", "tunnels.csv", "diagnosis.csv", "properties.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  for (const char* f : {"liggghts_n10/templates.liggghts", "lammps_n10/clumps.lammps",
                        "yade_n10/clumps.py", "pfc3d_n10/clumps.p3dat", "vtk_n10/library.vtm",
                        "vtk_n35/rock_01_equant_mesh.vtp", "vtk_n75/gallery.vtp"})
    EXPECT_TRUE(std::filesystem::exists(out + "/exports/" + f)) << f;

  // A second run finds every stage up to date.
  const auto again =
      testshapes::run_rockclump("run '" + scans.string() + "' -o '" + out + "' --quick -j 2");
  for (const char* s : {"inspect", "library", "exports", "pictures", "calibrate", "experiments",
                        "diagnose", "report"})
    EXPECT_NE(again.err.find(std::string(s) + std::string(12 - std::string(s).size(), ' ') +
                             "up to date"),
              std::string::npos)
        << s << "\n"
        << again.err;

  // Killed with SIGKILL (the run and the renderers it started) at three random moments, each
  // time started again: it resumes, redoing at most what was in flight (finished stages are
  // skipped; finished lab runs and experiments are kept in OUT/.cache), and ends with the
  // outputs of the uninterrupted run.
  const std::string killed = d.file("killed");
  std::mt19937 rng(11);
  for (int k = 0; k < 3; ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      const int null = ::open("/dev/null", O_WRONLY);
      dup2(null, 1), dup2(null, 2);
      execl(ROCKCLUMP_EXE, ROCKCLUMP_EXE, "run", scans.c_str(), "-o", killed.c_str(), "--quick",
            "-j", "2", nullptr);
      _exit(127);
    }
    setpgid(pid, pid);
    const double at = std::uniform_real_distribution<double>(0.1, 0.35)(rng) * run_s;
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    ::kill(-pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFSIGNALED(status)) break;  // it had finished: what it wrote is compared below
  }
  const auto resumed =
      testshapes::run_rockclump("run '" + scans.string() + "' -o '" + killed + "' --quick -j 2");
  EXPECT_EQ(resumed.exit_code, 1) << resumed.err;
  const auto a = outputs(out), b = outputs(killed);
  EXPECT_GT(a.size(), 100u);
  for (const auto& [name, bytes] : a) {
    const auto it = b.find(name);
    if (it == b.end()) {
      ADD_FAILURE() << name << " is missing after the resumed run";
      continue;
    }
    EXPECT_TRUE(it->second == bytes) << name << " differs from the uninterrupted run's";
  }
  for (const auto& [name, bytes] : b)
    EXPECT_TRUE(a.count(name)) << name << " is left over in the resumed run's folder";
}

// A folder `scans` in d holding one of the default rocks.
static std::string folder_of_one_scan(const testshapes::TempDir& d) {
  std::filesystem::create_directories(d.file("scans"));
  std::filesystem::copy_file(
      std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl",
      d.file("scans/rock.stl"));
  return d.file("scans");
}

// A lab that ran only the tilt test: the main job calibrates the wall friction alone, holds the
// other microproperties at their start (friction 0.73, kn 1.72 MN/m: the study's rule), runs the
// lab tests with them, and skips the diagnosis, which needs the study's four responses, saying
// why in the report; none of this is a failure (exit 0). Such data were refused at the
// calibration, after its full-size fills, and then failed the diagnosis.
TEST(RunCli, OnDataOfTheTiltTestAloneTheWallFrictionIsCalibratedAndTheDiagnosisSkipped) {
  testshapes::TempDir d;
  const std::string scans = folder_of_one_scan(d);
  const std::string measured = d.write("tilt.json", R"({"format": "rockclump-measured",
    "version": 1, "source": "a tilt test alone", "setup": {"particles": 0},
    "material": {"particle_density_kg_m3": {"value": 2610, "uncertainty": 26},
                 "equivalent_diameter_m": 0.032},
    "tests": {"wall-friction": {"friction_coefficient": {"value": 0.62, "uncertainty": 0.02}}}})");
  const std::string out = d.file("out");
  const auto r = testshapes::run_rockclump_limited(
      {"run", scans, "--measured", measured, "--quick", "-o", out}, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[7/8] diagnose    skipped: the measured data have no "
                       "fill.bulk_density_kg_m3"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("error:"), std::string::npos) << r.err;
  const auto props = nlohmann::json::parse(testshapes::slurp(out + "/properties.json"));
  EXPECT_NEAR(props["wall"]["friction"].get<double>(), 0.62, 0.05);
  EXPECT_DOUBLE_EQ(props["contact"]["kn_N_m"].get<double>(), 1.72e6);
  EXPECT_DOUBLE_EQ(props["particle_density_kg_m3"].get<double>(), 2610);
  EXPECT_TRUE(std::filesystem::exists(out + "/experiments.json"));
  EXPECT_FALSE(std::filesystem::exists(out + "/diagnosis.json"));
  EXPECT_NE(testshapes::slurp(out + "/report.html")
                .find("Not run: the measured data have no fill.bulk_density_kg_m3"),
            std::string::npos);
}

// Files named as the temporaries a write cut short by a kill leaves (atomic_write's
// PATH.tmp.PID.N, save_mesh's PATH.tmp.PID, POV-Ray's STEM.tmp.png), in an output folder a
// killed run left.
const char* const kInterruptedWrites[] = {
    "experiments/tunnel/tunnel_stages.csv.tmp.18080.23", ".cache/experiments/ab12.json.tmp.77.0",
    "exports/vtk_n10/rock.stl.tmp.4242", "pictures/rock_01.tmp.png"};

static std::string folder_with_interrupted_writes(testshapes::TempDir& d) {
  const std::string out = d.file("out");
  for (const char* f : kInterruptedWrites) {
    std::filesystem::create_directories(std::filesystem::path(out + "/" + f).parent_path());
    d.write("out/" + std::string(f), "half a file");
  }
  d.write("out/notes.tmp.txt", "the user's own");  // not a temporary's name: kept
  d.write("out/table.tmp.12a", "the user's own");
  std::filesystem::create_directories(out + "/.stamps");
  return out;
}

// A run killed while a write was in flight left that write's temporary file, and the resumed
// run, which wrote the file again under a temporary of its own, left the old one beside it.
// The next run on the folder takes every such temporary away, and only those; here it then
// stops at the scans' size check (a wrong --unit), before any stage.
TEST(RunCli, TheNextRunOnAFolderTakesAwayTheTemporariesOfWritesCutShortByAKill) {
  testshapes::TempDir d;
  const std::string scans = folder_of_one_scan(d);
  const std::string out = folder_with_interrupted_writes(d);
  const auto r =
      testshapes::run_rockclump_limited({"run", scans, "--unit", "um", "--quick", "-o", out}, {});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const char* f : kInterruptedWrites)
    EXPECT_FALSE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_TRUE(std::filesystem::exists(out + "/notes.tmp.txt"));
  EXPECT_TRUE(std::filesystem::exists(out + "/table.tmp.12a"));
}

// Two runs on one folder would take each other's temporaries for leftovers and mix their
// outputs: a run finding the folder held (an flock on OUT/.stamps/run.lock, which the kernel
// drops when its holder ends, however it ends) is refused in one line and touches nothing.
TEST(RunCli, ARunOnAFolderAnotherRunHoldsIsRefusedAndTouchesNothing) {
  testshapes::TempDir d;
  const std::string out = folder_with_interrupted_writes(d);
  const int fd = ::open((out + "/.stamps/run.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto r = testshapes::run_rockclump_limited({"run", "-o", out, "--quick"}, {});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: " + out + ": another rockclump run is writing this folder ("),
            std::string::npos)
      << r.err;
  for (const char* f : kInterruptedWrites) EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(out + "/inspect.json"));
  ::close(fd);
}
