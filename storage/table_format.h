// Renders a ResultTable for `btrl query` and `btrl sql`:
//   table     aligned columns for a terminal (numbers right-aligned, reals with 6 significant
//             digits, NULL shown as empty)
//   csv       RFC 4180 with a header row (reals exact: shortest round-trip decimals)
//   json      one JSON array of objects keyed by column name (reals exact, NULL as null)
//   markdown  a GitHub-flavoured Markdown table (like `table`, for pasting the paper's tables)
// Blobs print as x'hex' up to 32 bytes, else as "<blob N bytes>". Newlines and tabs inside text
// are shown as \n and \t in table and markdown, so a row stays one line.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "storage/result_table.h"

namespace btrl::storage {

enum class TableFormat { kTable, kCsv, kJson, kMarkdown };

// "table" | "csv" | "json" | "markdown"; kInvalidArgument naming the allowed values otherwise.
StatusOr<TableFormat> ParseTableFormat(std::string_view name);

// The rendered text, ending with a newline.
std::string FormatTable(const ResultTable& t, TableFormat format);

}  // namespace btrl::storage
