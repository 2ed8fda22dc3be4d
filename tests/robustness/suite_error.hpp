#pragma once
// The parse error of a suite text, for the tests of bad suites (scenario_test, expect_test).

#include <string>

#include "gaitgen/robustness/scenario.hpp"

namespace gaitgen::robustness::testing {

/// Parses `text` as the suite file "bad.yaml" and returns the error message ("" if it parsed).
inline std::string SuiteErrorOf(const std::string& text) {
  try {
    ParseSuite(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace gaitgen::robustness::testing
