#pragma once
// Headless Chromium for the tests that check a page as a browser lays it out (the report, the
// history page, the replay): one place for the flags that keep it offline, quiet and free of any
// state from an earlier run, so that each test only adds what it asks of the page.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "spawn.hpp"

namespace gaitgen::testing {

/// Whether the `chromium` command (Debian package chromium) is on PATH.
inline bool HaveChromium() { return !FindOnPath("chromium").empty(); }

/// The argument vector that opens `page` in headless Chromium under `timeout SECONDS`, with a
/// fresh profile in `profile_dir` and no network use of its own (no sync, updates or QUIC);
/// `extra` comes before the page: what to do with it (`--dump-dom`, `--screenshot=FILE`) and any
/// rendering flags.
inline std::vector<std::string> HeadlessChromiumArgv(int timeout_s, const std::filesystem::path& profile_dir,
                                                     const std::filesystem::path& page, std::vector<std::string> extra) {
  std::vector<std::string> argv = {"timeout",
                                   std::to_string(timeout_s),
                                   "chromium",
                                   "--headless",
                                   "--no-sandbox",
                                   "--no-first-run",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--user-data-dir=" + profile_dir.string()};
  for (std::string& arg : extra) argv.push_back(std::move(arg));
  argv.push_back("file://" + std::filesystem::absolute(page).string());
  return argv;
}

}  // namespace gaitgen::testing
