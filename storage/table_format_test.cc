#include "storage/table_format.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::storage {
namespace {

ResultTable Sample() {
  ResultTable t;
  t.columns = {"method", "n", "mean_return", "note"};
  t.rows.push_back({std::string("bt-sac"), int64_t{5}, 1234.56789, std::monostate{}});
  t.rows.push_back({std::string("sac"), int64_t{30}, -0.1, std::string("a,\"b\"\nc|d")});
  return t;
}

TEST(TableFormatTest, TableAlignsColumnsAndRightAlignsNumbers) {
  EXPECT_EQ(FormatTable(Sample(), TableFormat::kTable),
            "method   n  mean_return  note\n"
            "------  --  -----------  ----------\n"
            "bt-sac   5      1234.57\n"
            "sac     30         -0.1  a,\"b\"\\nc|d\n");
}

TEST(TableFormatTest, EmptyTableSaysSo) {
  ResultTable t;
  t.columns = {"run_id"};
  EXPECT_EQ(FormatTable(t, TableFormat::kTable), "run_id\n------\n(no rows)\n");
  EXPECT_EQ(FormatTable(t, TableFormat::kJson), "[]\n");
  EXPECT_EQ(FormatTable(t, TableFormat::kCsv), "run_id\n");
}

TEST(TableFormatTest, CsvQuotesPerRfc4180AndKeepsRealsExact) {
  EXPECT_EQ(FormatTable(Sample(), TableFormat::kCsv),
            "method,n,mean_return,note\n"
            "bt-sac,5,1234.56789,\n"
            "sac,30,-0.1,\"a,\"\"b\"\"\nc|d\"\n");
}

TEST(TableFormatTest, JsonIsOneArrayOfObjectsWithNulls) {
  EXPECT_EQ(FormatTable(Sample(), TableFormat::kJson),
            "[\n"
            "  {\"method\": \"bt-sac\", \"n\": 5, \"mean_return\": 1234.56789, \"note\": null},\n"
            "  {\"method\": \"sac\", \"n\": 30, \"mean_return\": -0.1, \"note\": \"a,\\\"b\\\"\\nc|d\"}\n"
            "]\n");
}

TEST(TableFormatTest, JsonWritesNonFiniteRealsAsNull) {
  ResultTable t;
  t.columns = {"x"};
  t.rows.push_back({std::nan("")});
  EXPECT_EQ(FormatTable(t, TableFormat::kJson), "[\n  {\"x\": null}\n]\n");
}

TEST(TableFormatTest, MarkdownIsAGfmTableWithEscapedPipes) {
  EXPECT_EQ(FormatTable(Sample(), TableFormat::kMarkdown),
            "| method | n | mean_return | note |\n"
            "| --- | ---: | ---: | --- |\n"
            "| bt-sac | 5 | 1234.57 |  |\n"
            "| sac | 30 | -0.1 | a,\"b\"\\nc\\|d |\n");
}

TEST(TableFormatTest, BlobsPrintAsHexOrTheirSize) {
  ResultTable t;
  t.columns = {"b"};
  t.rows.push_back({BlobCell{std::string("\x01\xab", 2)}});
  t.rows.push_back({BlobCell{std::string(100, 'x')}});
  EXPECT_EQ(FormatTable(t, TableFormat::kCsv), "b\nx'01ab'\n<blob 100 bytes>\n");
}

TEST(TableFormatTest, ParsesFormatNamesAndNamesTheAllowedOnes) {
  EXPECT_EQ(*ParseTableFormat("markdown"), TableFormat::kMarkdown);
  auto bad = ParseTableFormat("xml");
  EXPECT_EQ(bad.status().message(), "--format must be table, csv, json or markdown, got 'xml'");
}

}  // namespace
}  // namespace btrl::storage
