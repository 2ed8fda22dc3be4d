// libFuzzer target for the results.json reader that `merge` and the report use: any input must
// either fail to parse as JSON, or be rejected by ValidateResults with a "fuzz.json:" message, or
// pass and then be summarised without any exception. Anything else (another exception, a crash,
// a sanitizer report) is a bug. Build and run: lib/robustness/fuzz/run-fuzz.sh SECONDS.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gaitgen/robustness/report.hpp"
#include "gaitgen/robustness/results_schema.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace rb = gaitgen::robustness;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const gaitgen::io::Json j = gaitgen::io::Json::parse(text, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    rb::ValidateResults(j, "fuzz.json");
  } catch (const rb::ResultsError& e) {
    if (std::string(e.what()).rfind("fuzz.json: ", 0) != 0) std::abort();
    return 0;
  }
  // A document the validator accepts is safe for everything merge and the report read.
  try {
    (void)rb::SummaryMarkdown(j);
    (void)rb::ExpectedPlotCount(j);
  } catch (...) {
    std::abort();
  }
  return 0;
}
