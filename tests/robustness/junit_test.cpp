#include "gaitgen/robustness/junit.hpp"

#include <gtest/gtest.h>

namespace gaitgen::robustness {
namespace {

Evaluation OneOfEach() {
  Evaluation ev;
  ev.checks = {{"s", "convergence", -1, Outcome::kPass, "20/20"},
               {"s", "re-convergence after event 1 (a < b & \"c\")", 0, Outcome::kFail, "4/20 < 80% & 'so'"},
               {"v", "re-convergence after event 1 (zeta 3 -> 1)", 0, Outcome::kXfail, "known: 4 of 20"},
               {"v", "convergence", -1, Outcome::kXpass, "passes, remove the mark"}};
  return ev;
}

TEST(Junit, OneTestcasePerCheckWithFailuresAndSkips) {
  const std::string x = JunitXml(OneOfEach(), "default");
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  EXPECT_NE(x.find("<testsuite name=\"default\" tests=\"4\" failures=\"2\" errors=\"0\" skipped=\"1\">"), std::string::npos) << x;
  EXPECT_NE(x.find("<testcase classname=\"s\" name=\"convergence\"><system-out>20/20</system-out></testcase>"), std::string::npos)
      << x;
  // FAIL: a failure with the reason, names and reason escaped.
  EXPECT_NE(x.find("name=\"re-convergence after event 1 (a &lt; b &amp; &quot;c&quot;)\"><failure type=\"FAIL\" "
                   "message=\"4/20 &lt; 80% &amp; &apos;so&apos;\">"),
            std::string::npos)
      << x;
  // XFAIL: skipped with the reason; XPASS: a failure.
  EXPECT_NE(x.find("<skipped message=\"XFAIL: known: 4 of 20\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<failure type=\"XPASS\" message=\"passes, remove the mark\">"), std::string::npos) << x;
  int testcases = 0;
  for (auto at = x.find("<testcase "); at != std::string::npos; at = x.find("<testcase ", at + 1)) ++testcases;
  EXPECT_EQ(testcases, 4);
}

TEST(Junit, EscapesEveryMarkupCharacterAndDropsControls) {
  EXPECT_EQ(XmlEscape("<a href='x'>&\"</a>"), "&lt;a href=&apos;x&apos;&gt;&amp;&quot;&lt;/a&gt;");
  EXPECT_EQ(XmlEscape(std::string("a\x01"
                                  "b\nc")),
            "a b&#10;c");
  EXPECT_EQ(XmlEscape("ζ → 1"), "ζ → 1");  // UTF-8 passes through
}

}  // namespace
}  // namespace gaitgen::robustness
