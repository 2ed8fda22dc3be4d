#pragma once
/// \file exit_codes.hpp
/// The exit codes of `gaitgen robustness`, `robustness merge` and `robustness compare`:
///  0  every check passed (XFAIL counts as a pass) and every run completed; compare: no regression;
///  1  a check FAILed or XPASSed, a run crashed, timed out or diverged where not expected, an
///     output could not be written; compare: a significant regression, or a failed run in NEW;
///  2  bad input (flags, suite file, results file, different suites for compare), nothing run;
///  128 + signal (130 SIGINT, 143 SIGTERM) when interrupted.
/// The command line maps outcomes to these in one function (app/robustness_command.cpp).

namespace gaitgen::robustness {

inline constexpr int kExitPassed = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

/// 128 + the signal (Interrupted::signal, suite_runner.hpp), as a shell reports a process killed by it.
inline int InterruptedExitCode(int signal) { return 128 + signal; }

}  // namespace gaitgen::robustness
