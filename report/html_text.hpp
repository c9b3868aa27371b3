// Small pieces of HTML writing shared by the reconstruction report and the batch summary.
#pragma once

#include <string>
#include <vector>

namespace plantrec::html {

// Text made safe inside an element or a quoted attribute.
std::string escape(const std::string& text);
// RFC 4648 base64 (for data: URIs).
std::string base64(const std::vector<unsigned char>& bytes);
// A number with `decimals` places, or an em dash for a missing one (NaN).
std::string number(double value, int decimals);
// The page's <head> with its one style sheet, and the opening <body>.
std::string pageStart(const std::string& title);
constexpr const char* kPageEnd = "</body>\n</html>\n";

}  // namespace plantrec::html
