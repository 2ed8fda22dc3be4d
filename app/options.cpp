#include "options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace gaitgen::app {

CpgKind ParseCpgFlag(const std::string& value, const std::string& flag) {
  if (auto k = ParseCpg(value)) return *k;
  throw UsageError(fmt::format("{} '{}': expected one of matsuoka, vdp, coupled-matsuoka", flag, value));
}

Gait ParseGaitFlag(const std::string& value, const std::string& flag) {
  if (auto g = ParseGait(value)) return *g;
  throw UsageError(fmt::format("{} '{}': expected one of tripod, transition, wave", flag, value));
}

OrderingForm ParseOrderingFlag(const std::string& value, const std::string& flag) {
  if (auto f = ParseOrdering(value)) return *f;
  throw UsageError(fmt::format("{} '{}': expected one of paper, wrapped, sine", flag, value));
}

Preset ParsePresetFlag(const std::string& value, const std::string& flag) {
  if (auto p = ParsePreset(value)) return *p;
  throw UsageError(fmt::format("{} '{}': expected default or paper", flag, value));
}

void ApplySetFlags(AnyController& c, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw UsageError(fmt::format("--set '{}': expected NAME=VALUE", s));
    const std::string name = s.substr(0, eq), text = s.substr(eq + 1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
      throw UsageError(fmt::format("--set {}: value '{}' is not a finite number", name, text));
    if (!SetParameter(c, name, value)) {
      std::string names;
      for (auto n : ParameterNames(KindOf(c))) names += fmt::format("{}{}", names.empty() ? "" : ", ", n);
      throw UsageError(fmt::format("--set: unknown parameter '{}' for the {} CPG; expected one of {}", name, CpgName(KindOf(c)), names));
    }
  }
}

namespace {
CLI::Validator NumberCheck(bool positive) {
  return CLI::Validator(
      [positive](std::string& input) -> std::string {
        double v = 0.0;
        try {
          v = std::stod(input);
        } catch (...) {
          return fmt::format("value '{}' is not a number", input);
        }
        if (!std::isfinite(v)) return fmt::format("value '{}' is not finite", input);
        if (positive && !(v > 0.0)) return fmt::format("value '{}' is not positive (expected > 0)", input);
        return {};
      },
      positive ? "POSITIVE" : "FINITE");
}
}  // namespace

CLI::Validator FiniteNumber() { return NumberCheck(false); }
CLI::Validator PositiveFinite() { return NumberCheck(true); }

}  // namespace gaitgen::app
