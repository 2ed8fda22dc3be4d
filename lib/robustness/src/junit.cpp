#include "gaitgen/robustness/junit.hpp"

#include <fmt/format.h>

namespace gaitgen::robustness {

std::string XmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      case '\t': o += "&#9;"; break;
      case '\n': o += "&#10;"; break;
      case '\r': o += "&#13;"; break;
      default:
        if (c < 0x20 || c == 0x7f) o += ' ';  // not allowed in XML 1.0 (or invisible)
        else o += ch;
    }
  }
  return o;
}

std::string JunitXml(const Evaluation& ev, const std::string& suite) {
  const int failures = ev.Count(Outcome::kFail) + ev.Count(Outcome::kXpass);
  const int skipped = ev.Count(Outcome::kXfail) + ev.Count(Outcome::kPending);
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format(
      "<testsuites name=\"gaitgen robustness\" tests=\"{0}\" failures=\"{1}\" errors=\"0\" skipped=\"{2}\">\n"
      "  <testsuite name=\"{3}\" tests=\"{0}\" failures=\"{1}\" errors=\"0\" skipped=\"{2}\">\n",
      ev.checks.size(), failures, skipped, XmlEscape(suite));
  for (const Check& c : ev.checks) {
    x += fmt::format("    <testcase classname=\"{}\" name=\"{}\"", XmlEscape(c.scenario), XmlEscape(c.name));
    switch (c.outcome) {
      case Outcome::kPass: x += fmt::format("><system-out>{}</system-out></testcase>\n", XmlEscape(c.reason)); break;
      case Outcome::kFail:
        x += fmt::format("><failure type=\"FAIL\" message=\"{0}\">{0}</failure></testcase>\n", XmlEscape(c.reason));
        break;
      case Outcome::kXpass:
        x += fmt::format("><failure type=\"XPASS\" message=\"{0}\">{0}</failure></testcase>\n", XmlEscape(c.reason));
        break;
      case Outcome::kXfail: x += fmt::format("><skipped message=\"XFAIL: {}\"/></testcase>\n", XmlEscape(c.reason)); break;
      case Outcome::kPending: x += fmt::format("><skipped message=\"PENDING: {}\"/></testcase>\n", XmlEscape(c.reason)); break;
    }
  }
  return x + "  </testsuite>\n</testsuites>\n";
}

}  // namespace gaitgen::robustness
