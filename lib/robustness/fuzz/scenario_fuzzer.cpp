// libFuzzer target for the scenario parser: any input must either parse or throw ScenarioError
// (with a "source:line:" message); anything else — another exception, a crash, a sanitizer
// report — is a bug. Build and run: lib/robustness/fuzz/run-fuzz.sh SECONDS.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gaitgen/robustness/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gaitgen::robustness::Suite s = gaitgen::robustness::ParseSuite(text, "fuzz.yaml");
    // A parsed suite is internally consistent.
    for (const auto& sc : s.scenarios) {
      if (!(sc.duration > 0.0) || sc.seeds.empty()) std::abort();
      double last = 0.0;
      for (const auto& e : sc.events) {
        if (!(e.time > 0.0 && e.time < sc.duration) || e.time < last) std::abort();
        last = e.time;
      }
    }
  } catch (const gaitgen::robustness::ScenarioError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml:", 0) != 0) std::abort();
  }
  return 0;
}
