// Output files: what `--json` and `--trace` may replace, what they write as a stream, and what
// they refuse, checked before the run (lib/io/files.hpp states the rules).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "spawn.hpp"
#include "test_files.hpp"

namespace gaitgen::testing {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) { return FreshTestDir("out", name); }

std::string Read(const fs::path& p) { return ReadText(p); }

/// A short learning run; the tests add their output flags.
std::vector<std::string> Short(std::initializer_list<std::string> flags) {
  std::vector<std::string> args = {"learn", "--iterations", "200"};
  args.insert(args.end(), flags);
  return args;
}

TEST(OutputFiles, DevNullIsWrittenAsAStreamAndStaysADevice) {
  struct stat before {
  }, after{};
  ASSERT_EQ(stat("/dev/null", &before), 0);
  const ProgramResult r = RunGaitgen(Short({"--json", "/dev/null", "--trace", "/dev/zero"}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(stat("/dev/null", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(before.st_ino, after.st_ino);  // not replaced (as root it used to be)
  EXPECT_EQ(before.st_rdev, after.st_rdev);
}

TEST(OutputFiles, DevStdoutCarriesTheJsonAndTheSummaryMovesToStderr) {
  const ProgramResult r = RunGaitgen(Short({"--json", "/dev/stdout"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
  EXPECT_NE(r.err.find("learned a"), std::string::npos) << r.err;
}

TEST(OutputFiles, DevNullWorksForAnotherUser) {
  const fs::path setpriv = FindOnPath("setpriv");
  if (::geteuid() != 0 || setpriv.empty()) GTEST_SKIP() << "needs root and setpriv";
  const ProgramResult r = RunGaitgen(Short({"--json", "/dev/null"}));  // warm-up: the binary path is readable
  ASSERT_EQ(r.exit_code, 0);
  const ProgramResult other = RunProgram({setpriv.string(), "--reuid=65534", "--regid=65534", "--clear-groups", GAITGEN_BINARY,
                                          "learn", "--iterations", "200", "--json", "/dev/null"});
  EXPECT_EQ(other.exit_code, 0) << other.err;
}

TEST(OutputFiles, AFifoIsWrittenInPlace) {
  const fs::path d = Fresh("fifo");
  const fs::path fifo = d / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = Read(fifo); });
  const ProgramResult r = RunGaitgen(Short({"--json", fifo.string()}));
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(got)) << got;
  struct stat st {};
  ASSERT_EQ(lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  fs::remove_all(d);
}

TEST(OutputFiles, ASymlinkIsFollowedAndStaysALink) {
  const fs::path d = Fresh("link");
  { std::ofstream(d / "target.json") << "old"; }
  fs::permissions(d / "target.json", fs::perms(0640));
  fs::create_symlink("target.json", d / "link.json");
  const ProgramResult r = RunGaitgen(Short({"--json", (d / "link.json").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(d / "link.json"));
  EXPECT_TRUE(nlohmann::json::accept(Read(d / "target.json")));
  EXPECT_EQ(fs::status(d / "target.json").permissions() & fs::perms::all, fs::perms(0640));  // the mode is kept
  fs::remove_all(d);
}

// A path is one argument, whatever it contains: a name a shell would read as two commands or
// a command substitution is written as the file of that name, and nothing else runs.
TEST(OutputFiles, ShellMetacharactersInAPathAreTakenLiterally) {
  const fs::path d = Fresh("metachars");
  const std::string name = "a;touch PWNED $(touch PWNED2) `touch PWNED3` | touch PWNED4 > x.json";
  ProgramOptions in_d;
  in_d.cwd = d;
  const ProgramResult r = RunGaitgen(Short({"--json", name}), in_d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(Read(d / name))) << Read(d / name);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(d)) files.push_back(e.path().filename().string());
  EXPECT_EQ(files, std::vector<std::string>{name});  // no PWNED*, no x.json
  fs::remove_all(d);
}

struct Refused {
  std::string name;
  std::vector<std::string> flags;  // {d} is the test's folder
  std::string must_mention;
};

class OutputRefused : public ::testing::TestWithParam<Refused> {};

TEST_P(OutputRefused, BeforeTheRunWithExitTwoNamingTheFlag) {
  const fs::path d = Fresh("refused-" + GetParam().name);
  fs::create_directories(d / "folder");
  fs::create_symlink(d / "nowhere" / "x.json", d / "dangling.json");
  std::vector<std::string> args = {"learn", "--iterations", "100000000"};
  for (std::string flag : GetParam().flags) {
    for (auto at = flag.find("{d}"); at != std::string::npos; at = flag.find("{d}")) flag.replace(at, 3, d.string());
    args.push_back(flag);
  }
  // A long run: a refusal after the run would take seconds; before it, it is immediate.
  const ProgramResult r = RunGaitgen(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "nowhere"));
  EXPECT_FALSE(fs::exists(d / "same.json"));
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(
    Paths, OutputRefused,
    ::testing::Values(Refused{"same_path", {"--json", "{d}/same.json", "--trace", "{d}/same.json"}, "are the same file"},
                      Refused{"same_stdout", {"--json", "-", "--trace", "/dev/stdout"}, "are the same file"},
                      Refused{"folder", {"--json", "{d}/folder"}, "--json '"},
                      Refused{"missing_folder", {"--trace", "{d}/nowhere/t.csv"}, "--trace '"},
                      Refused{
                          "dangling_link", {"--json", "{d}/dangling.json"}, "symbolic link to something that does not exist"}),
    [](const auto& test_info) { return test_info.param.name; });

TEST(OutputFiles, AFileOfAnotherUserIsNotReplaced) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file away";
  const fs::path d = Fresh("owner");
  { std::ofstream(d / "theirs.json") << "theirs"; }
  ASSERT_EQ(chown((d / "theirs.json").c_str(), 65534, 65534), 0);
  const ProgramResult r = RunGaitgen(Short({"--json", (d / "theirs.json").string()}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("owned by another user"), std::string::npos) << r.err;
  EXPECT_EQ(Read(d / "theirs.json"), "theirs");
  fs::remove_all(d);
}

TEST(OutputFiles, AWriteErrorOnStandardOutputExitsNonZero) {
  ProgramOptions to_full;
  to_full.stdout_path = "/dev/full";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"learn", "--iterations", "200"},
        std::vector<std::string>{"learn", "--iterations", "200", "--json", "-"},
        std::vector<std::string>{"walk", "--duration", "0.5", "--learn-iterations", "200"}}) {
    if (!GAITGEN_CLI_HAS_WALK && args.front() == "walk") continue;  // no world, no walk
    const ProgramResult r = RunGaitgen(args, to_full);
    const std::string cmd = ::testing::PrintToString(args) + " > /dev/full";
    EXPECT_EQ(r.exit_code, 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << cmd << "\n" << r.err;
  }
}

TEST(WorldlessBuild, WalkSaysTheBuildHasNoWorld) {
  if (GAITGEN_CLI_HAS_WALK) GTEST_SKIP() << "this build has the world";
  const ProgramResult r = RunGaitgen({"walk", "--duration", "3"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("GAITGEN_BUILD_WORLD=OFF"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gaitgen::testing
