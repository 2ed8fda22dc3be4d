#pragma once
/// \file junit.hpp
/// JUnit XML of a results document's checks (`gaitgen robustness --junit FILE`): one <testcase>
/// per check, classname = the scenario, name = the check. FAIL and XPASS are <failure> with the
/// reason, XFAIL and PENDING are <skipped message="reason">. Every text is XML-escaped.

#include <string>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/checks.hpp"

namespace gaitgen::robustness {

/// The JUnit XML text of `evaluation`; `suite` names the <testsuite>.
std::string JunitXml(const Evaluation& evaluation, const std::string& suite);

/// Escapes `s` for XML text and attribute values (&, <, >, ", ') and drops the control characters
/// XML 1.0 cannot hold.
std::string XmlEscape(const std::string& s);

}  // namespace gaitgen::robustness
