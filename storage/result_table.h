// ResultTable: named columns and rows of typed cells (SQL NULL, integer, real, text, blob) — the
// result of an ad-hoc read-only query and what `btrl query` / `btrl sql` print (table_format.h).
//
// Thread safety: a value.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace btrl::storage {

struct BlobCell {
  std::string bytes;
  bool operator==(const BlobCell&) const = default;
};

using Cell = std::variant<std::monostate, int64_t, double, std::string, BlobCell>;

struct ResultTable {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  // each row has columns.size() cells
};

}  // namespace btrl::storage
