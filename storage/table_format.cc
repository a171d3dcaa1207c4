#include "storage/table_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "storage/internal/json.h"

namespace btrl::storage {
namespace {

using internal::AppendJsonString;
using internal::FormatDouble;

bool IsNumber(const Cell& c) {
  return std::holds_alternative<int64_t>(c) || std::holds_alternative<double>(c);
}

std::string BlobText(const BlobCell& b) {
  if (b.bytes.size() > 32) return "<blob " + std::to_string(b.bytes.size()) + " bytes>";
  std::string out = "x'";
  char buf[4];
  for (unsigned char c : b.bytes) {
    std::snprintf(buf, sizeof(buf), "%02x", c);
    out += buf;
  }
  return out + "'";
}

std::string ExactReal(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatDouble(v);
}

// The text of a cell: `human` rounds reals and keeps rows on one line.
std::string CellText(const Cell& c, bool human) {
  if (const auto* i = std::get_if<int64_t>(&c)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&c)) {
    if (!human) return ExactReal(*d);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", *d);
    return buf;
  }
  if (const auto* b = std::get_if<BlobCell>(&c)) return BlobText(*b);
  if (const auto* s = std::get_if<std::string>(&c)) {
    if (!human) return *s;
    std::string out;
    for (char ch : *s) {
      if (ch == '\n') out += "\\n";
      else if (ch == '\t') out += "\\t";
      else if (ch == '\r') out += "\\r";
      else out += ch;
    }
    return out;
  }
  return "";  // NULL
}

// Display width: UTF-8 continuation bytes take no column.
size_t Width(const std::string& s) {
  return std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
}

// A column is right-aligned when every non-NULL cell in it is a number.
std::vector<bool> NumericColumns(const ResultTable& t) {
  std::vector<bool> numeric(t.columns.size(), true);
  for (const auto& row : t.rows) {
    for (size_t j = 0; j < row.size() && j < numeric.size(); ++j) {
      if (!std::holds_alternative<std::monostate>(row[j]) && !IsNumber(row[j])) numeric[j] = false;
    }
  }
  return numeric;
}

void Pad(std::string* out, const std::string& s, size_t width, bool right) {
  const size_t pad = width > Width(s) ? width - Width(s) : 0;
  if (right) out->append(pad, ' ');
  *out += s;
  if (!right) out->append(pad, ' ');
}

std::string Aligned(const ResultTable& t) {
  const std::vector<bool> numeric = NumericColumns(t);
  std::vector<std::vector<std::string>> cells;
  std::vector<size_t> width(t.columns.size());
  for (size_t j = 0; j < t.columns.size(); ++j) width[j] = Width(t.columns[j]);
  for (const auto& row : t.rows) {
    cells.emplace_back();
    for (size_t j = 0; j < row.size(); ++j) {
      cells.back().push_back(CellText(row[j], /*human=*/true));
      width[j] = std::max(width[j], Width(cells.back().back()));
    }
  }
  std::string out;
  auto line = [&](const std::vector<std::string>& v) {
    std::string l;
    for (size_t j = 0; j < v.size(); ++j) {
      if (j > 0) l += "  ";
      Pad(&l, v[j], width[j], numeric[j]);
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    out += l + "\n";
  };
  line(t.columns);
  std::vector<std::string> rule;
  for (size_t w : width) rule.push_back(std::string(w, '-'));
  line(rule);
  for (const auto& r : cells) line(r);
  if (t.rows.empty()) out += "(no rows)\n";
  return out;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Csv(const ResultTable& t) {
  std::string out;
  auto line = [&](const std::vector<std::string>& fields) {
    for (size_t j = 0; j < fields.size(); ++j) {
      if (j > 0) out += ',';
      out += CsvField(fields[j]);
    }
    out += '\n';
  };
  line(t.columns);
  for (const auto& row : t.rows) {
    std::vector<std::string> fields;
    for (const Cell& c : row) fields.push_back(CellText(c, /*human=*/false));
    line(fields);
  }
  return out;
}

std::string Json(const ResultTable& t) {
  if (t.rows.empty()) return "[]\n";
  std::string out = "[\n";
  for (size_t i = 0; i < t.rows.size(); ++i) {
    out += "  {";
    for (size_t j = 0; j < t.rows[i].size(); ++j) {
      if (j > 0) out += ", ";
      AppendJsonString(&out, t.columns[j]);
      out += ": ";
      const Cell& c = t.rows[i][j];
      const double* d = std::get_if<double>(&c);
      if (std::holds_alternative<std::monostate>(c) || (d != nullptr && !std::isfinite(*d))) {
        out += "null";
      } else if (IsNumber(c)) {
        out += CellText(c, /*human=*/false);
      } else {
        AppendJsonString(&out, CellText(c, /*human=*/false));
      }
    }
    out += i + 1 < t.rows.size() ? "},\n" : "}\n";
  }
  return out + "]\n";
}

std::string MarkdownCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string Markdown(const ResultTable& t) {
  const std::vector<bool> numeric = NumericColumns(t);
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    out += '|';
    for (const std::string& c : cells) {
      out += ' ';
      out += c;
      out += " |";
    }
    out += '\n';
  };
  std::vector<std::string> header, rule;
  for (size_t j = 0; j < t.columns.size(); ++j) {
    header.push_back(MarkdownCell(t.columns[j]));
    rule.push_back(numeric[j] ? "---:" : "---");
  }
  line(header);
  line(rule);
  for (const auto& row : t.rows) {
    std::vector<std::string> cells;
    for (const Cell& c : row) cells.push_back(MarkdownCell(CellText(c, /*human=*/true)));
    line(cells);
  }
  return out;
}

}  // namespace

StatusOr<TableFormat> ParseTableFormat(std::string_view name) {
  if (name == "table") return TableFormat::kTable;
  if (name == "csv") return TableFormat::kCsv;
  if (name == "json") return TableFormat::kJson;
  if (name == "markdown") return TableFormat::kMarkdown;
  return InvalidArgumentError("--format must be table, csv, json or markdown, got '" +
                              std::string(name) + "'");
}

std::string FormatTable(const ResultTable& t, TableFormat format) {
  switch (format) {
    case TableFormat::kTable: return Aligned(t);
    case TableFormat::kCsv: return Csv(t);
    case TableFormat::kJson: return Json(t);
    case TableFormat::kMarkdown: return Markdown(t);
  }
  return "";
}

}  // namespace btrl::storage
