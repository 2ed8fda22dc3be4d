// The command line's answers to the hostile review of the non-suite commands: bad input is refused
// before anything runs (exit 2, naming the flag, the value and what was expected), an output never
// replaces an input, a failed command leaves none of its files, standard output carries one thing.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "spawn.hpp"
#include "test_files.hpp"

namespace gaitgen::testing {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) { return FreshTestDir("review", name); }

// Used by the walk tests only, which a world-less build leaves out.
[[maybe_unused]] std::string Read(const fs::path& p) { return ReadText(p); }

bool Mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Bad input: exit 2, the "gaitgen: error:" prefix and every part of `parts` in the message.
void ExpectUsageError(const std::vector<std::string>& args, const std::vector<std::string>& parts,
                      const ProgramOptions& options = {}) {
  const ProgramResult r = RunGaitgen(args, options);
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  EXPECT_EQ(r.exit_code, 2) << joined << "\n" << r.err;
  EXPECT_TRUE(Mentions(r.err, "gaitgen: error:")) << joined << "\n" << r.err;
  for (const std::string& p : parts) EXPECT_TRUE(Mentions(r.err, p)) << joined << ": no '" << p << "' in\n" << r.err;
}

// --- learn ---------------------------------------------------------------------------------

// Finding 5: a diverged run's metrics say it diverged, and the steps it ran are recorded.
TEST(ReviewLearn, DivergedRunsJsonAgreesWithItself) {
  const ProgramResult r = RunGaitgen({"learn", "--a0", "1e308", "--json", "-"});
  ASSERT_EQ(r.exit_code, 3) << r.err;  // 3: diverged
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["diverged"].get<bool>());
  EXPECT_TRUE(j["metrics"]["diverged"].get<bool>());
  EXPECT_TRUE(j["metrics"]["period_measured"].is_null());
  EXPECT_EQ(j["iterations"], 20000);
  ASSERT_TRUE(j.contains("iterations_run"));
  EXPECT_EQ(j["iterations_run"], j["diverged_at_step"]);
  EXPECT_LT(j["iterations_run"].get<int>(), 20000);
  EXPECT_TRUE(Mentions(r.err, std::to_string(j["iterations_run"].get<int>()) + " of 20000 iterations")) << r.err;
}

// Finding 7: --trace - owns standard output; the summary moves to standard error.
TEST(ReviewLearn, TraceOnStdoutIsNotMixedWithTheSummary) {
  const ProgramResult r = RunGaitgen({"learn", "--iterations", "200", "--trace", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("step,t,", 0), 0u) << r.out.substr(0, 200);
  EXPECT_TRUE(Mentions(r.err, "gaitgen learn:")) << r.err;
}

// Finding 8: a failing output leaves none of the others.
TEST(ReviewLearn, AFailingTraceLeavesNoJson) {
  const fs::path d = Fresh("learn-full");
  const ProgramResult r =
      RunGaitgen({"learn", "--iterations", "200", "--json", (d / "j2.json").string(), "--trace", "/dev/full"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(fs::exists(d / "j2.json"));
  EXPECT_TRUE(fs::is_empty(d)) << "temporary files left";
}

// Finding 8: a folder that takes no new file (/proc) is refused before the run, as usage.
TEST(ReviewLearn, AnOutputInProcIsRefusedBeforeTheRun) {
  ExpectUsageError({"learn", "--json", "/proc/version"}, {"--json '/proc/version'", "cannot create a file in folder '/proc'"});
}

// Finding 14: an empty path is refused, not taken for "not given".
TEST(ReviewLearn, EmptyPathsAreRefused) {
  ExpectUsageError({"learn", "--json", ""}, {"--json", "empty path"});
  ExpectUsageError({"learn", "--trace", ""}, {"--trace", "empty path"});
}

// Finding 15: a step so small that every learned figure is NaN is refused.
TEST(ReviewLearn, DtOutOfItsRangeIsRefused) {
  ExpectUsageError({"learn", "--dt", "1e-300"}, {"--dt", "1e-300", "[0.0001, 1]"});
  ExpectUsageError({"learn", "--dt", "2"}, {"--dt", "[0.0001, 1]"});
}

// Finding 16: integer flags say what they expected, with the usual prefix.
TEST(ReviewLearn, IntegerFlagsNameTheirRange) {
  ExpectUsageError({"learn", "--iterations", "99999999999999999999"}, {"--iterations", "[1, 2147483647]"});
  ExpectUsageError({"learn", "--legs", "abc"}, {"--legs", "'abc'", "expected an even number of legs from 4 to 8"});
  ExpectUsageError({"learn", "--trace-every", "1e9999"}, {"--trace-every", "not an integer", "[1, 2147483647]"});
  ExpectUsageError({"learn", "--iterations", "0"}, {"--iterations", "[1, 2147483647]"});
}

// Finding 12: the help labels each parameter with the CPGs that have it.
TEST(ReviewLearn, HelpLabelsCouplingAsCoupledOnly) {
  const ProgramResult r = RunGaitgen({"learn", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  bool seen = false;
  for (std::string line; std::getline(lines, line);)
    if (Mentions(line, " coupling in ")) {
      seen = true;
      EXPECT_TRUE(Mentions(line, "(coupled Matsuoka only)")) << line;
    }
  EXPECT_TRUE(seen) << r.out;
  // And the label is right: the Matsuoka CPG has no coupling.
  ExpectUsageError({"learn", "--cpg", "matsuoka", "--set", "coupling=0.2"}, {"coupling"});
  EXPECT_EQ(RunGaitgen({"learn", "--cpg", "coupled-matsuoka", "--iterations", "200", "--set", "coupling=0.2"}).exit_code, 0);
}

#if GAITGEN_CLI_HAS_WALK
// --- walk ----------------------------------------------------------------------------------

// Finding 1: a CPG time map that would run unboundedly many controller steps per physics step
// is refused (it used to hang), and so is one so slow its learning time has 300 digits.
TEST(ReviewWalk, CpgTimePerSecondIsBounded) {
  ExpectUsageError({"walk", "--duration", "1", "--cpg-time-per-second", "1e300"},
                   {"--cpg-time-per-second", "1e300", "[0.01, 1000]"});
  ExpectUsageError({"walk", "--duration", "1", "--cpg-time-per-second", "1e-300"}, {"--cpg-time-per-second", "[0.01, 1000]"});
  ExpectUsageError({"walk", "--duration", "1", "--friction", "1e300"}, {"--friction", "(0, 10]"});
}

// Finding 2: an output may not replace the robot model the walk reads.
TEST(ReviewWalk, AnOutputThatIsTheUrdfIsRefused) {
  const fs::path d = Fresh("urdf");
  const fs::path urdf = d / "my.urdf";
  fs::copy_file(fs::path(GAITGEN_SOURCE_DIR) / "models/phantomx/phantomx.urdf", urdf);
  const std::string before = Read(urdf);
  for (const char* flag : {"--trace", "--json", "--replay"})
    ExpectUsageError({"walk", "--duration", "1", "--urdf", urdf.string(), flag, urdf.string()}, {flag, "--urdf", "input"});
  EXPECT_EQ(Read(urdf), before);
}

// Finding 7: --trace - and --replay - own standard output.
TEST(ReviewWalk, TraceAndReplayOnStdoutAreNotMixedWithTheSummary) {
  const ProgramResult t = RunGaitgen({"walk", "--duration", "1", "--trace", "-"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.rfind("t,", 0), 0u) << t.out.substr(0, 200);
  EXPECT_TRUE(Mentions(t.err, "gaitgen walk:")) << t.err;
  const ProgramResult r = RunGaitgen({"walk", "--duration", "1", "--replay", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("<!DOCTYPE html>", 0), 0u) << r.out.substr(0, 200);
  EXPECT_TRUE(Mentions(r.err, "gaitgen walk:")) << r.err;
}

// Finding 8: a failing output leaves none of the others.
TEST(ReviewWalk, AFailingOutputLeavesNoOtherFile) {
  const fs::path d = Fresh("walk-full");
  const ProgramResult a = RunGaitgen({"walk", "--duration", "1", "--trace", (d / "t2.csv").string(), "--replay", "/dev/full"});
  EXPECT_EQ(a.exit_code, 1) << a.err;
  const ProgramResult b = RunGaitgen({"walk", "--duration", "1", "--json", (d / "j1.json").string(), "--trace", "/dev/full"});
  EXPECT_EQ(b.exit_code, 1) << b.err;
  EXPECT_TRUE(fs::is_empty(d)) << "files left behind";
}

// Finding 10: a walk that ends within the transient has no maxima, as it has no height.
TEST(ReviewWalk, ShortWalkHasNoTiltMaxima) {
  const ProgramResult r = RunGaitgen({"walk", "--duration", "1", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["max_roll_rad"].is_null()) << j["max_roll_rad"];
  EXPECT_TRUE(j["max_pitch_rad"].is_null()) << j["max_pitch_rad"];
  EXPECT_TRUE(j["body_height_m"].is_null());
  EXPECT_TRUE(Mentions(r.err, "max roll nan rad")) << r.err;
}

// Finding 9: the walk's JSON records the world's solver switches as world-accuracy does.
TEST(ReviewWalk, JsonRecordsEverySolverSwitch) {
  const ProgramResult r = RunGaitgen({"walk", "--duration", "0.1", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto w = nlohmann::json::parse(r.out)["config"]["world"];
  for (const char* key : {"joint_space_servo_response", "joint_space_contact_response", "compact_solver_rows"})
    EXPECT_TRUE(w.contains(key) && w[key].is_boolean()) << key;
}

// Finding 14: empty paths are refused.
TEST(ReviewWalk, EmptyPathsAreRefused) {
  for (const char* flag : {"--urdf", "--json", "--trace", "--replay"})
    ExpectUsageError({"walk", "--duration", "1", flag, ""}, {flag, "empty path"});
}

// Finding 15: flags that would be ignored or coarsened are refused.
TEST(ReviewWalk, IgnoredOrCoarsenedFlagsAreRefused) {
  ExpectUsageError({"walk", "--duration", "3", "--lost-at", "2.5"}, {"--lost-at 2.5", "needs --legs-lost"});
  ExpectUsageError({"walk", "--duration", "3", "--legs-lost", "4", "--lost-at", "1", "--restored-at", "100"},
                   {"--restored-at 100", "--duration 3"});
  ExpectUsageError({"walk", "--duration", "1", "--trace-period", "0.001"}, {"--trace-period 0.001", "physics step"});
  ExpectUsageError({"walk", "--learn-iterations", "3000000000"}, {"--learn-iterations", "[1, 2147483647]"});
}

// Finding 17: a wrong GAITGEN_MODELS_DIR is named.
TEST(ReviewWalk, WrongModelsDirIsNamed) {
  ProgramOptions o;
  o.env = {{"GAITGEN_MODELS_DIR", "/nonexistent"}};
  ExpectUsageError({"walk", "--duration", "1"}, {"GAITGEN_MODELS_DIR '/nonexistent'"}, o);
}

// --- world-accuracy ------------------------------------------------------------------------

// Finding 6: the duration is range-checked (the figures need a walk past the 5 s transient), the
// seeds are distinct, a setting has a key and sets it once. All refused before any walk.
TEST(ReviewWorldAccuracy, BadInputIsRefusedBeforeAnyWalk) {
  ExpectUsageError({"world-accuracy", "--duration", "1e20", "--seeds", "1", "--quiet"}, {"--duration", "1e20", "(5, 10000000]"});
  ExpectUsageError({"world-accuracy", "--duration", "1e-9", "--seeds", "1", "--quiet"}, {"--duration", "(5, 10000000]"});
  ExpectUsageError({"world-accuracy", "--seeds", "1,1", "--quiet"}, {"--seeds '1,1'", "seed 1 is listed twice"});
  ExpectUsageError({"world-accuracy", "--setting", "x:", "--quiet"}, {"--setting 'x:'", "no KEY=VALUE"});
  ExpectUsageError({"world-accuracy", "--setting", "x:contact_erp=0.2,contact_erp=0.3", "--quiet"},
                   {"contact_erp is given twice"});
  ExpectUsageError({"world-accuracy", "--json", "", "--quiet"}, {"--json", "empty path"});
}
#endif

}  // namespace
}  // namespace gaitgen::testing
