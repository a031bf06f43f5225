#include "params/parameter_table.h"

namespace pgt::params {
namespace {

long double bound(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (s == "inf") return std::numeric_limits<long double>::infinity();
  if (s == "-inf") return -std::numeric_limits<long double>::infinity();
  std::string why;
  const auto v = parse_value<double>(s, why);
  if (!v) throw std::logic_error("parameter range bound '" + s + "': " + why);
  return *v;
}

std::string number(long double v) { return format_value(static_cast<double>(v)); }

}  // namespace

Range::Range(std::string interval) : text(std::move(interval)) {
  const std::string& t = text;
  const auto comma = t.find(',');
  if (t.size() < 5 || (t.front() != '[' && t.front() != '(') || (t.back() != ']' && t.back() != ')') ||
      comma == std::string::npos)
    throw std::logic_error("parameter range '" + t + "': write it as [lo, hi], (lo, hi], ...");
  lo_open = t.front() == '(';
  hi_open = t.back() == ')';
  lo = bound(t.substr(1, comma - 1));
  hi = bound(t.substr(comma + 1, t.size() - comma - 2));
}

bool Range::contains(long double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }

std::string Range::rule() const {
  const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
  if (!no_lo && no_hi) return std::string("must be ") + (lo_open ? "> " : ">= ") + number(lo);
  if (no_lo && !no_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + number(hi);
  return "must be in " + text;
}

}  // namespace pgt::params
