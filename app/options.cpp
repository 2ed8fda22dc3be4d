#include "options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "gaitgen/io/files.hpp"

namespace gaitgen::app {

CpgKind ParseCpgFlag(const std::string& value, const std::string& flag) {
  if (auto k = ParseCpg(value)) return *k;
  throw UsageError(fmt::format("{} '{}': expected one of matsuoka, vdp, coupled-matsuoka", flag, value));
}

Gait ParseGaitFlag(const std::string& value, const std::string& flag) {
  // Six legs (walk, the suite): the names Table 1 has.
  if (auto g = ParseGait(value); g && NamedDutyFactor(*g, kLegs)) return *g;
  throw UsageError(fmt::format("{} '{}': expected one of tripod, transition, wave", flag, value));
}

std::string GaitNamesFor(int n_legs) {
  std::string names;
  for (Gait g : {Gait::kTripod, Gait::kTransition, Gait::kTrot, Gait::kWalk, Gait::kWave})
    if (NamedDutyFactor(g, n_legs)) names += fmt::format("{}{}", names.empty() ? "" : ", ", GaitName(g));
  return names;
}

OrderingForm ParseOrderingFlag(const std::string& value, const std::string& flag) {
  if (auto f = ParseOrdering(value)) return *f;
  throw UsageError(fmt::format("{} '{}': expected one of paper, wrapped, sine", flag, value));
}

Preset ParsePresetFlag(const std::string& value, const std::string& flag) {
  if (auto p = ParsePreset(value)) return *p;
  throw UsageError(fmt::format("{} '{}': expected one of {}{}", flag, value, PresetNames(), PresetRenameHint(value)));
}

std::vector<std::pair<std::string, double>> ParseSetFlags(CpgKind kind, const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw UsageError(fmt::format("--set '{}': expected NAME=VALUE", s));
    const std::string name = s.substr(0, eq), text = s.substr(eq + 1);
    // Names, ranges and messages are the registry's (parameters.hpp), as in suite files and the API.
    if (CheckParameter(kind, name, 1.0) == ParameterCheck::kUnknownName)
      throw UsageError(fmt::format("--set {}: {}", s, UnknownParameterMessage(kind, name)));
    const ParameterRange& range = *FindParameterRange(name);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    // Subnormal values (below 2.2e-308 in magnitude) lose precision: refused like overflow.
    if (ec == std::errc::result_out_of_range ||
        (ec == std::errc() && value != 0.0 && std::isfinite(value) && !std::isnormal(value)))
      throw UsageError(fmt::format("--set {}: value '{}' is too small or too large for a double; expected {} in {}", s, text,
                                   name, RangeText(range)));
    if (ec != std::errc() || end != text.data() + text.size() || text.empty())
      throw UsageError(fmt::format("--set {}: value '{}' is not a number; expected {} in {}", s, text, name, RangeText(range)));
    if (const std::string problem = ParameterProblem(kind, name, value); !problem.empty())
      throw UsageError(fmt::format("--set {}: {}", s, problem));
    out.emplace_back(name, value);
  }
  return out;
}

void ApplySetFlags(AnyController& c, const std::vector<std::string>& sets) {
  for (const auto& [name, value] : ParseSetFlags(KindOf(c), sets))
    if (!SetParameter(c, name, value))
      throw UsageError(fmt::format("--set {}={}: {}", name, ValueText(value), ParameterProblem(KindOf(c), name, value)));
}

void ApplySetFlags(ControllerConfig& config, CpgKind kind, const std::vector<std::string>& sets) {
  for (const auto& [name, value] : ParseSetFlags(kind, sets)) *FieldIn(*FindParameter(name), config, kind) = value;
}

std::string PresetHelp() {
  return fmt::format(
      "Parameter preset, one of {}: robust = plain plus the mechanisms that keep the gait; plain = the project's "
      "learning law alone (the paper's values except kappa 0.05, sigma2 0.2 and eq. 3's sine form; called 'default' until "
      "2026-12-24); paper = the paper's values where it prints one, eq. 3 as printed (`gaitgen parameters` lists every "
      "value)",
      PresetNames());
}

std::uint64_t ParseSeedFlag(const std::string& text, const std::string& flag) {
  // Digits only: strtoull would accept " -1" and wrap it to 2^64 - 1.
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() ||
      end != text.data() + text.size())
    throw UsageError(fmt::format("{} '{}': expected an integer in [0, 18446744073709551615]", flag, text));
  return v;
}

void CheckOutputFlags(const std::vector<std::pair<std::string, std::string>>& flag_and_path,
                      const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (std::size_t i = 0; i < flag_and_path.size(); ++i) {
    const auto& [flag, path] = flag_and_path[i];
    if (path.empty()) continue;  // not given (an empty value given is refused by NonEmptyPath)
    for (const auto& [in_flag, in_path] : inputs)
      if (!in_path.empty() && io::SameOutput(in_path, path))
        throw UsageError(fmt::format("{} '{}' is the input {} '{}'; refusing to overwrite an input (give another file)", flag,
                                     path, in_flag, in_path));
    try {
      io::CheckOutputPath(path, flag);
    } catch (const io::OutputError& e) {
      throw UsageError(e.what());
    }
    for (std::size_t k = 0; k < i; ++k)
      if (!flag_and_path[k].second.empty() && io::SameOutput(flag_and_path[k].second, path))
        throw UsageError(fmt::format("{} '{}' and {} '{}' are the same file; give each its own", flag_and_path[k].first,
                                     flag_and_path[k].second, flag, path));
  }
}

bool IsStandardOutput(const std::string& path) { return !path.empty() && io::SameOutput(path, "-"); }

namespace {
enum class Sign { kAny, kPositive, kNonNegative };
CLI::Validator NumberCheck(Sign sign) {
  return CLI::Validator(
      [sign](std::string& input) -> std::string {
        double v = 0.0;
        const auto [end, ec] = std::from_chars(input.data(), input.data() + input.size(), v);
        if (ec == std::errc::result_out_of_range || (ec == std::errc() && v != 0.0 && std::isfinite(v) && !std::isnormal(v)))
          return fmt::format("value '{}' is too small or too large for a double", input);
        if (ec != std::errc() || end != input.data() + input.size() || input.empty())
          return fmt::format("value '{}' is not a number", input);
        if (!std::isfinite(v)) return fmt::format("value '{}' is not finite", input);
        if (sign == Sign::kPositive && !(v > 0.0)) return fmt::format("value '{}' is not positive (expected > 0)", input);
        if (sign == Sign::kNonNegative && !(v >= 0.0)) return fmt::format("value '{}' is negative (expected >= 0)", input);
        return {};
      },
      sign == Sign::kPositive ? "POSITIVE" : (sign == Sign::kNonNegative ? "NON-NEGATIVE" : "FINITE"));
}
}  // namespace

GaitPattern ParseGaitPatternFlags(int n_legs, const std::optional<std::string>& gait, const std::optional<double>& duty,
                                  const std::optional<std::string>& legs_lost) {
  if (!ValidLegCount(n_legs))
    throw UsageError(fmt::format("--legs {}: expected an even number of legs from 4 to {}", n_legs, kMaxLegs));
  if (gait && duty)
    throw UsageError(
        fmt::format("--gait '{}' and --duty {}: give one of them (a named gait has its own duty factor)", *gait, *duty));
  GaitPattern intact;
  if (duty) {
    if (!ValidDutyFactor(*duty))
      throw UsageError(
          fmt::format("--duty {}: expected a duty factor (fraction of the cycle a foot is down) in [0.5, 1)", *duty));
    intact = MakeGaitPattern(n_legs, *duty);
  } else {
    const std::string name = gait.value_or(n_legs == 6 ? "tripod" : n_legs == 4 ? "trot" : "");
    const std::string names = GaitNamesFor(n_legs);
    if (name.empty()) intact = MakeGaitPattern(n_legs, 0.5);
    else {
      const auto parsed = ParseGait(name);
      const auto named = parsed ? MakeNamedGaitPattern(n_legs, *parsed) : std::nullopt;
      if (!named) throw UsageError(fmt::format("--gait '{}': expected one of {} for {} legs (or --duty β)", name, names, n_legs));
      intact = *named;
    }
  }
  LegMask active = AllLegs(n_legs);
  if (legs_lost) {
    const std::string& text = *legs_lost;
    auto bad = [&](const std::string& why) {
      return UsageError(
          fmt::format("--legs-lost '{}': {}; expected distinct leg indices 0..{} separated by commas", text, why, n_legs - 1));
    };
    std::size_t at = 0;
    while (true) {
      const std::size_t comma = text.find(',', at);
      const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      int leg = -1;
      const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), leg);
      if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() ||
          end != item.data() + item.size())
        throw bad(fmt::format("'{}' is not a leg index", item));
      if (leg >= n_legs) throw bad(fmt::format("leg {} does not exist on {} legs", leg, n_legs));
      if (!HasLeg(active, leg)) throw bad(fmt::format("leg {} is listed twice", leg));
      active = static_cast<LegMask>(active & ~(1u << leg));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (active == 0) throw bad("no leg would be left");
  }
  return MaskGaitPattern(intact, active);
}

CLI::Validator FiniteNumber() { return NumberCheck(Sign::kAny); }

CLI::Validator FiniteInRange(double low, double high, bool low_open) {
  const CLI::Validator finite = NumberCheck(Sign::kAny);
  const std::string range = fmt::format("{}{}, {}]", low_open ? "(" : "[", low, high);
  return CLI::Validator(
      [finite, low, high, low_open, range](std::string& input) -> std::string {
        if (std::string problem = finite(input); !problem.empty()) return problem + fmt::format(" (expected {})", range);
        const double v = std::strtod(input.c_str(), nullptr);
        if ((low_open ? !(v > low) : !(v >= low)) || !(v <= high))
          return fmt::format("value '{}' is out of range; expected a number in {}", input, range);
        return {};
      },
      "NUMBER in " + range);
}

CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        return input.empty() ? "empty path; expected a file name (leave the flag out for no file)" : std::string();
      },
      "");
}

CLI::Validator IntegerInRange(long long low, long long high, const std::string& expected) {
  const std::string what = expected.empty() ? fmt::format("an integer in [{}, {}]", low, high) : expected;
  return CLI::Validator(
      [low, high, what](std::string& input) -> std::string {
        long long v = 0;
        const char* begin = input.data();
        const char* last = input.data() + input.size();
        if (begin != last && *begin == '+') ++begin;
        const auto [end, ec] = std::from_chars(begin, last, v);
        if (input.empty() || ec == std::errc::invalid_argument || end != last)
          return fmt::format("value '{}' is not an integer; expected {}", input, what);
        if (ec == std::errc::result_out_of_range || v < low || v > high)
          return fmt::format("value '{}' is out of range; expected {}", input, what);
        return {};
      },
      fmt::format("INT in [{}, {}]", low, high));
}
CLI::Validator PositiveFinite() { return NumberCheck(Sign::kPositive); }
CLI::Validator NonNegativeFinite() { return NumberCheck(Sign::kNonNegative); }

}  // namespace gaitgen::app
