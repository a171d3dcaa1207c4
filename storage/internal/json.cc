#include "storage/internal/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace btrl::storage::internal {

std::string FormatDouble(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

StatusOr<std::string> NumberListJson(const std::vector<double>& values, std::string_view what) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return InvalidArgumentError(std::string(what) + "[" + std::to_string(i) +
                                  "] is not a finite number");
    }
    if (i > 0) out += ',';
    out += FormatDouble(values[i]);
  }
  out += ']';
  return out;
}

StatusOr<std::vector<double>> ParseNumberListJson(std::string_view text) {
  auto bad = [&] { return DataLossError("not a JSON list of numbers: '" + std::string(text) + "'"); };
  std::vector<double> out;
  size_t i = 0;
  auto skip = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n')) ++i;
  };
  skip();
  if (i >= text.size() || text[i] != '[') return bad();
  ++i;
  skip();
  if (i < text.size() && text[i] == ']') return out;
  while (true) {
    skip();
    double v = 0;
    const auto r = std::from_chars(text.data() + i, text.data() + text.size(), v);
    if (r.ec != std::errc()) return bad();
    out.push_back(v);
    i = r.ptr - text.data();
    skip();
    if (i >= text.size()) return bad();
    if (text[i] == ']') break;
    if (text[i] != ',') return bad();
    ++i;
  }
  ++i;
  skip();
  if (i != text.size()) return bad();
  return out;
}

void AppendJsonString(std::string* out, std::string_view s) {
  out->push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': *out += "\\\""; break;
      case '\\': *out += "\\\\"; break;
      case '\n': *out += "\\n"; break;
      case '\r': *out += "\\r"; break;
      case '\t': *out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          *out += buf;
        } else {
          out->push_back(ch);
        }
    }
  }
  out->push_back('"');
}

}  // namespace btrl::storage::internal
