#pragma once
/// \file html_escape.hpp
/// The one HTML escape of the robustness pages (report.html, compare.html) and the one Markdown
/// escape of their Markdown forms (summary.md, compare.md, the CI job summary): text from a suite
/// or a results file becomes inert in element content and quoted attribute values, and in
/// Markdown.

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

/// Text from a suite or a results file made inert in Markdown (GitHub's dialect): control
/// characters (newlines included) become spaces, so nothing starts a new line, heading or table
/// row; '|' cannot end a cell; '`', '[', ']', '*', '\\' and a leading '#' are backslash-escaped, so no
/// code span, link, emphasis or heading opens; '<', '>' and '&' become entities, so no HTML tag
/// reaches a renderer that allows some.
inline std::string Md(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) o += ' ';
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '|' || c == '`' || c == '[' || c == ']' || c == '*' || c == '\\' || (c == '#' && i == 0)) {
      o += '\\';
      o += static_cast<char>(c);
    } else {
      o += static_cast<char>(c);
    }
  }
  return o;
}

}  // namespace gaitgen::robustness
