#pragma once
// The page skeleton every HTML report of the bench shares (run, suite, sweep, tune, compare): the
// head (doctype, language, charset, title) and one stylesheet that starts with the bench's base
// rules (font, colours, tables) so the pages look alike, followed by the page's own rules.
#include <string>

namespace pgt::eval {

// "<!DOCTYPE html>" up to and including "<body>\n": `title` is escaped; `page_css` (rules of the
// page's own classes, or overrides of the base) follows the base rules in the one <style>.
std::string html_page_begin(const std::string& title, const std::string& page_css = "");

// "</body>\n</html>\n".
std::string html_page_end();

// Page rules for reports whose tables are mostly numbers (sweep, tune): cells right-aligned, class
// `l` left-aligned, tables spaced, the page at most 1600 px wide.
inline constexpr const char* kNumberTablesCss =
    "body{margin:2em;max-width:1600px}table{margin:1em 0}td,th{text-align:right}td.l,th.l{text-align:left}\n";

}  // namespace pgt::eval
