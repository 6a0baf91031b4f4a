// The bad-input catalogue (docs/bad-input.md, tests/corpus/bad_inputs/catalogue.json): every
// reader (scans, libraries, scenarios, properties, measured data) is given at least 15 broken
// inputs, and each gets exactly its recorded line `error: FILE: what (hint)`, exit code 2 and no
// output. The page lists the same lines, so what a user reads is what the program says.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/run.h"

namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

const std::string kCorpus = std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/";

}  // namespace

TEST(BadInputs, EveryBrokenInputOfEveryReaderGetsItsOneDocumentedErrorLineAndExitCodeTwo) {
  const auto cat = nlohmann::json::parse(testshapes::slurp(kCorpus + "bad_inputs/catalogue.json"));
  const std::string doc =
      testshapes::slurp(std::string(ROCKCLUMP_SOURCE_DIR) + "/docs/bad-input.md");
  std::map<std::string, int> per_reader;
  for (const auto& x : cat) {
    const std::string file = kCorpus + x["file"].get<std::string>();
    SCOPED_TRACE(x["reader"].get<std::string>() + " " + x["name"].get<std::string>());
    ASSERT_TRUE(x.contains("message")) << "not recorded: make_bad_inputs.py --record";
    testshapes::TempDir out;
    std::string args = x["command"].get<std::string>();
    args = replace_all(args, "{}", "'" + file + "'");
    const std::string lib = kCorpus + "bad_inputs/library_base.json";
    args = replace_all(args, "LIB", "'" + lib + "'");
    args = replace_all(args, "OUT", out.path().string());
    const auto r = testshapes::run_rockclump(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    std::string errors;
    size_t lines = 0;
    for (size_t at = 0; at < r.err.size();) {
      const size_t end = r.err.find('\n', at);
      const std::string line = r.err.substr(at, end == std::string::npos ? end : end - at);
      if (line.rfind("error: ", 0) == 0) errors += (lines++ ? "\n" : "") + line;
      at = end == std::string::npos ? r.err.size() : end + 1;
    }
    EXPECT_EQ(lines, 1u) << r.err;
    const std::string want = x["message"].get<std::string>();
    EXPECT_EQ(
        replace_all(replace_all(replace_all(errors, file, "FILE"), out.path().string(), "OUT"), lib,
                    "LIB"),
        want);
    EXPECT_NE(doc.find(replace_all(want, "|", "\\|")), std::string::npos)
        << "docs/bad-input.md is out of date: make_bad_inputs.py --doc docs/bad-input.md";
    // Nothing half-written: the scratch folder holds no output file.
    size_t files = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(out.path()))
      files += e.is_regular_file();
    EXPECT_EQ(files, 0u);
    ++per_reader[x["reader"].get<std::string>()];
  }
  for (const char* reader : {"mesh", "library", "scenario", "properties", "measured"})
    EXPECT_GE(per_reader[reader], 15) << reader;
}

// The main job checks what it is given before it writes anything.
TEST(BadInputs,
     RunRefusesBadMeasuredDataABadSampleSizeOrAnOutputFolderItCannotMakeBeforeWritingAnything) {
  testshapes::TempDir d;
  const std::string out = d.file("out");
  const std::string measured = kCorpus + "bad_inputs/measured/porosity_above_one.json";
  auto r = testshapes::run_rockclump("run --measured '" + measured + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error: " + measured +
                       ": /tests/fill/porosity/value: a porosity must be between 0 and 1 "
                       "(docs/calibration.md)\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  // A negative sample size (0 is the study's full containers).
  for (const char* option : {"--particles", "--experiment-particles"}) {
    r = testshapes::run_rockclump("run " + std::string(option) + " -5 -o '" + out + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "error: " + std::string(option) + ": must be 0 (full size) or more (e.g. 40)\n");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // A folder below a file cannot be made, even by root.
  const std::string file = d.write("a_file", "x");
  r = testshapes::run_rockclump("run -o '" + file + "/out'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: " + file + "/out: cannot create the output folder: ", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

// A command line that does not parse gets the same one line as any bad input, naming the
// (sub)command whose options to look up: a number that is not one, a count out of range, an
// unknown command. (The parser's own report was two lines, without "error:".)
TEST(BadInputs, ACommandLineThatDoesNotParseGetsOneErrorLineNamingTheCommand) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"fit rock.stl -n ten",
       "error: rockclump fit: Could not convert: --spheres = ten (rockclump fit --help lists the "
       "options)\n"},
      {"simulate s.json -o out --threads -1",
       "error: rockclump simulate: --threads: Value -1 not in range 0 to 4096 (rockclump "
       "simulate --help lists the options)\n"},
      {"library build rock.stl -o lib.json -j -2",
       "error: rockclump library build: --jobs: Value -2 not in range 0 to 4096 (rockclump "
       "library build --help lists the options)\n"},
      {"fit rock.stl --seed -5",  // (an unsigned seed accepted a negative one)
       "error: rockclump fit: --seed: Value -5 not in range 0 to 9223372036854775807 (rockclump "
       "fit --help lists the options)\n"},
      {"frobnicate",
       "error: rockclump: unknown command 'frobnicate' (rockclump --help lists the "
       "commands)\n"},
  };
  for (const auto& [args, line] : cases) {
    SCOPED_TRACE(args);
    const auto r = testshapes::run_rockclump(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, line);
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(testshapes::run_rockclump("fit --help").exit_code, 0);
}

// The main job's scans: a mistyped folder is refused before an output folder is made for it (it
// was taken as one scan that failed, after the output folder and its inspect.json were written),
// a folder with no scan in it says which files count, and scans far from the measured size name
// their unit.
TEST(BadInputs, TheMainJobOnAFolderThatIsNotThereHoldsNoScanOrHasTheWrongUnitWritesNothing) {
  testshapes::TempDir d;
  const std::string out = d.file("out");
  const auto missing =
      testshapes::run_rockclump_limited({"run", d.file("scnas"), "--quick", "-o", out}, {});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "error: " + d.file("scnas") +
                             ": no such file or folder (name a folder of scans, or none for the "
                             "default rocks)\n");
  std::filesystem::create_directories(d.file("empty"));
  d.write("empty/notes.txt", "scans to come\n");
  const auto empty =
      testshapes::run_rockclump_limited({"run", d.file("empty"), "--quick", "-o", out}, {});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_EQ(empty.err,
            "error: " + d.file("empty") + ": no scan files found (.stl, .ply, .obj or .off)\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  // Scans in mm read as cm are ten times the measured particles' 32 mm: refused at once, with
  // the unit that fits (they showed only at stage 5, as a compression test that blew up).
  std::filesystem::create_directories(d.file("scans"));
  std::filesystem::copy_file(
      std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl",
      d.file("scans/rock.stl"));
  const auto cm = testshapes::run_rockclump_limited(
      {"run", d.file("scans"), "--unit", "cm", "--quick", "-o", out}, {});
  EXPECT_EQ(cm.exit_code, 2);
  EXPECT_NE(cm.err.find("error: --unit: the scans' median equivalent diameter is "),
            std::string::npos)
      << cm.err;
  EXPECT_NE(cm.err.find(" mm in cm, "), std::string::npos) << cm.err;
  EXPECT_NE(cm.err.find("times the measured particles' 32 mm (--unit mm makes them "),
            std::string::npos)
      << cm.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A pipe or a device named like an input: a pipe that no one writes blocked every reader for
// ever, and /dev/zero behind a library's name was read without end. Each reader refuses them.
TEST(BadInputs, APipeOrADeviceNamedLikeAnInputIsRefusedAndNothingWaitsOnIt) {
  testshapes::TempDir d;
  const std::string pipe = d.file("pipe.json"), zero = d.file("zero.json");
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", zero);
  const std::string lib = d.file("lib.json");
  const auto built = testshapes::run_rockclump_limited(
      {"library", "build", std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl",
       "-n", "3", "-o", lib},
      {});
  ASSERT_EQ(built.exit_code, 0) << built.err;
  testshapes::RunLimits limits;
  limits.seconds = 60;
  for (const std::string& f : {pipe, zero}) {
    const std::vector<std::vector<std::string>> commands = {
        {"simulate", f, "-o", d.file("out")},
        {"library", "show", f},
        {"experiment", "fill", "--library", lib, "--props", f},
        {"calibrate", "--measured", f, "--library", lib, "-o", d.file("p.json")},
    };
    for (const auto& args : commands) {
      SCOPED_TRACE(args[0] + " " + f);
      const auto r = testshapes::run_rockclump_limited(args, limits);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(
          r.err.find("error: " + f + ": is not a regular file (a device, a pipe or a socket)"),
          std::string::npos)
          << r.err;
    }
  }
}
