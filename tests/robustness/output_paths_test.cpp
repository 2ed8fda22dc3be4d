// The output paths of the robustness commands (review F9, F10): a symbolic link among them is
// refused, never followed; compare writes its two files together or not at all; a bad --out names
// the flag. Each case: exit 2, the message names the flag and path, and nothing is written.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gaitgen/io/files.hpp"
#include "gaitgen/robustness/scenario.hpp"
#include "gaitgen/robustness/suite_runner.hpp"
#include "test_util.hpp"

namespace gaitgen::robustness {
namespace {

using namespace gaitgen::robustness::testing;

/// A results folder of a tiny controller-only suite (two runs), made once.
const fs::path& Results() {
  static const fs::path dir = [] {
    const fs::path d = FreshDir("outputs-results") / "r";
    RunnerOptions o;
    o.out = d;
    RunSuite(
        ParseSuite("suite: s\nscenarios:\n  - {name: a, cpg: vdp, duration: 40, seeds: [1, 2], traced_seeds: 0}\n", "s.yaml"), o);
    return d;
  }();
  return dir;
}

struct Ran {
  int code;
  std::string err;
};

Ran Gaitgen(const std::vector<std::string>& args, const fs::path& d) {
  const gaitgen::testing::ProgramResult r = RunGaitgen(args, {.stdout_path = d / "stdout.txt"});
  return {r.exit_code, r.err};
}

TEST(OutputPaths, CompareRefusesALinkPlantedInItsOutFolder) {
  const fs::path d = FreshDir("outputs-compare-link");
  WriteText(d / "victim.txt", "victim\n");
  fs::create_directories(d / "co");
  fs::create_symlink(d / "victim.txt", d / "co" / "compare.md");
  const Ran r = Gaitgen({"robustness", "compare", Results().string(), Results().string(), "--out", (d / "co").string()}, d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out '" + (d / "co" / "compare.md").string() + "': is a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(d / "victim.txt"), "victim\n");
  EXPECT_FALSE(fs::exists(d / "co" / "compare.html"));
}

TEST(OutputPaths, CompareWritesBothFilesOrNeither) {
  const fs::path d = FreshDir("outputs-compare-half");
  fs::create_directories(d / "co" / "compare.html");  // a folder where a file goes
  const Ran r = Gaitgen({"robustness", "compare", Results().string(), Results().string(), "--out", (d / "co").string()}, d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out '" + (d / "co" / "compare.html").string() + "': is a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "co" / "compare.md"));
  // An empty --out is refused (it wrote nothing and exited 0), a dangling link names the flag.
  const Ran empty = Gaitgen({"robustness", "compare", Results().string(), Results().string(), "--out", ""}, d);
  EXPECT_EQ(empty.code, 2) << empty.err;
  EXPECT_NE(empty.err.find("--out ''"), std::string::npos) << empty.err;
  fs::create_symlink(d / "nowhere", d / "dangling");
  const Ran dangling =
      Gaitgen({"robustness", "compare", Results().string(), Results().string(), "--out", (d / "dangling").string()}, d);
  EXPECT_EQ(dangling.code, 2) << dangling.err;
  EXPECT_NE(dangling.err.find("--out '" + (d / "dangling").string() + "': is a symbolic link to something that does not exist"),
            std::string::npos)
      << dangling.err;
  EXPECT_FALSE(fs::exists(d / "nowhere"));
  // A fresh folder gets both.
  ASSERT_EQ(Gaitgen({"robustness", "compare", Results().string(), Results().string(), "--out", (d / "new").string()}, d).code, 0);
  EXPECT_TRUE(fs::is_regular_file(d / "new" / "compare.md"));
  EXPECT_TRUE(fs::is_regular_file(d / "new" / "compare.html"));
}

TEST(OutputPaths, JunitAndHistoryRefuseALink) {
  const fs::path d = FreshDir("outputs-junit-link");
  WriteText(d / "victim.txt", "victim\n");
  fs::create_symlink(d / "victim.txt", d / "j.xml");
  const Ran merge =
      Gaitgen({"robustness", "merge", Results().string(), "--out", (d / "m").string(), "--junit", (d / "j.xml").string()}, d);
  EXPECT_EQ(merge.code, 2) << merge.err;
  EXPECT_NE(merge.err.find("--junit '" + (d / "j.xml").string() + "': is a symbolic link"), std::string::npos) << merge.err;
  EXPECT_FALSE(fs::exists(d / "m"));
  fs::create_directories(d / "h");
  fs::create_symlink(d / "victim.txt", d / "h" / "index.html");
  const Ran history = Gaitgen({"robustness", "history", Results().string(), "--out", (d / "h").string()}, d);
  EXPECT_EQ(history.code, 2) << history.err;
  EXPECT_NE(history.err.find("--out '" + (d / "h" / "index.html").string() + "': is a symbolic link"), std::string::npos)
      << history.err;
  EXPECT_EQ(ReadText(d / "victim.txt"), "victim\n");
}

TEST(OutputPaths, TheLibraryRuleRefusesLinksOnlyWhenAsked) {
  const fs::path d = FreshDir("outputs-io");
  WriteText(d / "target.txt", "old\n");
  fs::create_symlink(d / "target.txt", d / "link.txt");
  EXPECT_THROW(io::WriteFileAtomically(d / "link.txt", "new\n", io::Links::kRefuse), io::OutputError);
  EXPECT_EQ(ReadText(d / "target.txt"), "old\n");
  EXPECT_TRUE(fs::is_symlink(d / "link.txt"));
  io::WriteFileAtomically(d / "link.txt", "new\n");  // --json and --trace follow a link
  EXPECT_EQ(ReadText(d / "target.txt"), "new\n");
}

}  // namespace
}  // namespace gaitgen::robustness
