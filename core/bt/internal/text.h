// Small string helpers shared by the parser and port conversion. Internal to btrl_bt.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>

namespace btrl::bt::internal {

// Without leading and trailing blanks (space, tab, CR, LF).
inline std::string_view Trim(std::string_view s) {
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// `s` in double quotes, for messages.
inline std::string Quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

}  // namespace btrl::bt::internal
