#include "evaluation/io/html_page.h"

#include "evaluation/io/text_tools.h"

namespace pgt::eval {
namespace {

// The base look: the run report's (system font, light grey page, white tables with light rules).
constexpr const char* kBaseCss =
    "body{font-family:system-ui,-apple-system,\"Segoe UI\",Roboto,sans-serif;color:#222;background:#f6f7f9}\n"
    "table{border-collapse:collapse;background:#fff;font-size:13px}\n"
    "th,td{padding:4px 9px;border:1px solid #e1e4e8}\n"
    "th{background:#eef1f5;font-weight:600}\n";

}  // namespace

std::string html_page_begin(const std::string& title, const std::string& page_css) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
         "</title>\n<style>\n" + kBaseCss + page_css + "</style>\n</head>\n<body>\n";
}

std::string html_page_end() { return "</body>\n</html>\n"; }

}  // namespace pgt::eval
