#pragma once
/// \file html_escape.hpp
/// The one HTML escape of the robustness pages (report.html, compare.html): text from a suite or a
/// results file becomes inert in element content and in quoted attribute values.

#include <string>

namespace gaitgen::robustness {

/// `s` with <, >, &, " and ' replaced by entities.
inline std::string Html(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else if (c == '\'') o += "&#39;";
    else o += c;
  }
  return o;
}

}  // namespace gaitgen::robustness
