// Text into HTML: the one escaper every page of qpole uses (report.html, the
// judge's and the tuning's pages, the agent's animation).
#ifndef QPOLE_REPORT_HTML_H_
#define QPOLE_REPORT_HTML_H_

#include <string>
#include <string_view>

namespace qpole {

// `text` with &, <, >, " and ' replaced by entities, so that it is safe in
// element content and in quoted attribute values alike.
std::string HtmlEscape(std::string_view text);

}  // namespace qpole

#endif  // QPOLE_REPORT_HTML_H_
