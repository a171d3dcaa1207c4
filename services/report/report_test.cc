// WriteReport end to end on the fixture database: every file is written, the tables on disk are
// the rendered ones, the figures are real SVG and PNG drawn by gnuplot and can be redrawn from
// the files the report leaves, and index.html states the sweep's provenance and its problems.
#include "services/report/report.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <filesystem>

#include "services/report/sweep_data.h"
#include "services/report/table1.h"
#include "services/report/table2.h"
#include "services/report/testing/png_image.h"
#include "services/report/testing/report_fixture.h"
#include "services/report/text_file.h"
#include "storage/result_reader.h"
#include "storage/testing/temp_dir.h"

namespace btrl::report {
namespace {

namespace fs = std::filesystem;
using storage::testing::ReadFileBytes;

bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// "" when the file is an XML document whose root element is <svg> with width and height.
std::string CheckSvg(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return std::string("not XML: ") + doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr) return "no root element";
  if (std::string(root->Name()) != "svg") return std::string("root is <") + root->Name() + ">";
  if (!root->Attribute("width") || !root->Attribute("height")) return "<svg> without width/height";
  // Something is drawn: gnuplot writes paths for the curves and bands.
  if (!root->FirstChildElement()) return "empty <svg>";
  return "";
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("fixture.db");
    fixture_ = testing::BuildReportFixture(db_);
  }
  ReportOptions Options(int64_t sweep, const std::string& out) { return Options(std::vector{sweep}, out); }
  ReportOptions Options(std::vector<int64_t> sweeps, const std::string& out) {
    ReportOptions o;
    o.db_path = db_;
    o.sweeps = std::move(sweeps);
    o.out_dir = dir_.File(out);
    return o;
  }

  storage::testing::TempDir dir_;
  std::string db_;
  testing::ReportFixture fixture_;
};

TEST_F(ReportTest, WritesTablesFiguresAndIndex) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)";
  const ReportOptions o = Options(fixture_.table1_sweep, "report");
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();

  // The tables on disk are exactly the rendered ones (their text is pinned in table1_test.cc).
  auto reader = storage::ResultReader::Open(db_);
  ASSERT_TRUE(reader.ok());
  auto data = LoadSweep(**reader, fixture_.table1_sweep);
  ASSERT_TRUE(data.ok());
  const Table1 t = BuildTable1(*data);
  EXPECT_EQ(ReadFileBytes(o.out_dir + "/table1.md"), Table1Markdown(t));
  EXPECT_EQ(ReadFileBytes(o.out_dir + "/table1.tex"), Table1Latex(t));
  EXPECT_EQ(ReadFileBytes(o.out_dir + "/table1.csv"), Table1Csv(t));

  for (const char* f : {"index.html", "convergence.md", "convergence.csv", "fig4a.gp", "plot.sh",
                        "data/fig4a_n1_bt-sac.dat", "data/fig4a_n1_sac.dat", "data/fig4a_n5_bt-sac.dat",
                        "data/fig4a_n5_sac.dat"}) {
    EXPECT_TRUE(fs::is_regular_file(o.out_dir + "/" + f)) << f;
  }
  // The validation-set runs are not learning-curve panels.
  EXPECT_FALSE(fs::exists(o.out_dir + "/data/fig4a_n4_bt-sac.dat"));

  EXPECT_EQ(CheckSvg(o.out_dir + "/fig4a.svg"), "");
  const std::string png = ReadFileBytes(o.out_dir + "/fig4a.png");
  testing::PngHeader header;
  ASSERT_EQ(testing::CheckPngStructure(png, &header), "");
  EXPECT_GE(header.width, 400u);
  EXPECT_GE(header.height, 300u);
  testing::RgbaImage image;
  std::string error;
  ASSERT_TRUE(testing::ReadPng(o.out_dir + "/fig4a.png", &image, &error)) << error;
  const testing::InkStats ink = testing::Ink(image, 0, 0, image.width, image.height);
  EXPECT_GT(ink.ink_fraction, 0.01) << "the PNG is (nearly) blank";
  EXPECT_GT(ink.distinct_colors, 20);

  // The data file has the mean and the band of the finished seeds only.
  const std::string dat = ReadFileBytes(o.out_dir + "/data/fig4a_n5_bt-sac.dat");
  EXPECT_NE(dat.find("2 of 3 seeds finished"), std::string::npos) << dat;
  EXPECT_NE(dat.find("\n0 100 0 100 100 2\n"), std::string::npos) << dat;

  const std::string gp = ReadFileBytes(o.out_dir + "/fig4a.gp");
  EXPECT_NE(gp.find("BT-SAC (n = 2 of 3 seeds)"), std::string::npos);
  EXPECT_NE(gp.find("set arrow from 300, graph 0 to 300, graph 1"), std::string::npos);  // BT-SAC n = 1

  const std::string html = ReadFileBytes(o.out_dir + "/index.html");
  for (const char* s : {"<table id=\"table1\">", "<img src=\"fig4a.svg\"", "0123abcd", "table1-fixture",
                        "BT-SAC, n = 5, K = 3: 2 of 3 seeds finished (seed 2 failed: worker lost)",
                        "SAC, n = 5, K = 3: 2 of 3 seeds finished (seed 2 running)", "1520 ± 28 (n = 2 of 3)",
                        "sweep not finished", "Trained on validation set (n = 4)", "num_seeds: 3",
                        "; the config expands to 12 runs"}) {
    EXPECT_NE(html.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(summary->notes.size(), 2u);
}

TEST_F(ReportTest, FiguresRedrawFromTheFilesTheReportLeaves) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)";
  const ReportOptions o = Options(fixture_.fig4b_sweep, "fig4b");
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();
  EXPECT_TRUE(summary->notes.empty());
  const std::string svg = o.out_dir + "/fig4b.svg", png = o.out_dir + "/fig4b.png";
  EXPECT_EQ(CheckSvg(svg), "");
  fs::remove(svg);
  fs::remove(png);
  ASSERT_EQ(std::system(("sh " + o.out_dir + "/plot.sh").c_str()), 0);
  EXPECT_EQ(CheckSvg(svg), "");
  EXPECT_EQ(testing::CheckPngStructure(ReadFileBytes(png)), "");
  const std::string html = ReadFileBytes(o.out_dir + "/index.html");
  EXPECT_NE(html.find("Commit</th><td>unknown"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"fig4b.svg\""), std::string::npos);
}

TEST_F(ReportTest, WithoutGnuplotEverythingElseIsWrittenAndTheFailureIsReported) {
  ReportOptions o = Options(fixture_.table1_sweep, "nognuplot");
  o.gnuplot = "/nonexistent/gnuplot";
  auto summary = WriteReport(o);
  ASSERT_FALSE(summary.ok());
  EXPECT_EQ(summary.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(summary.status().message().find("gnuplot-nox"), std::string::npos) << summary.status();
  EXPECT_TRUE(fs::is_regular_file(o.out_dir + "/table1.md"));
  EXPECT_TRUE(fs::is_regular_file(o.out_dir + "/fig4a.gp"));
  EXPECT_FALSE(fs::exists(o.out_dir + "/fig4a.svg"));
  const std::string html = ReadFileBytes(o.out_dir + "/index.html");
  EXPECT_NE(html.find("figure fig4a not rendered"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
}

TEST_F(ReportTest, BadInputWritesNothing) {
  auto missing_sweep = WriteReport(Options(42, "none"));
  ASSERT_FALSE(missing_sweep.ok());
  EXPECT_EQ(missing_sweep.status().code(), StatusCode::kNotFound);
  ReportOptions o = Options(fixture_.table1_sweep, "none");
  o.db_path = dir_.File("missing.db");
  auto missing_db = WriteReport(o);
  ASSERT_FALSE(missing_db.ok());
  EXPECT_EQ(missing_db.status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(fs::exists(dir_.File("none")));
  EXPECT_FALSE(fs::exists(dir_.File("missing.db")));
  auto two_tasks = WriteReport(Options({fixture_.table1_sweep, fixture_.fig4b_sweep}, "none"));
  ASSERT_FALSE(two_tasks.ok());
  EXPECT_EQ(two_tasks.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(two_tasks.status().message(), "sweep " + std::to_string(fixture_.fig4b_sweep) +
                                              " is of task obstacle2d-forbidden, sweep " +
                                              std::to_string(fixture_.table1_sweep) + " of obstacle2d: report them apart");
  auto twice = WriteReport(Options({fixture_.table1_sweep, fixture_.table1_sweep}, "none"));
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(dir_.File("none")));
}

TEST_F(ReportTest, SweepsRunApartMakeOneTable) {
  // Table 1's flat-SAC column as its own sweep, reported with the BT-SAC sweep: one table with an
  // n = 30 row, each sweep's config, commit and wall time on the page.
  ReportOptions o = Options({fixture_.table1_sweep, fixture_.sac_column_sweep}, "both");
  o.gnuplot = "";
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();
  const std::string md = ReadFileBytes(o.out_dir + "/table1.md");
  EXPECT_NE(md.find("| 30 | \u2013 | 1750 \u00b1 71 | \u2013 | \u2013 | 0.0 \u00b1 0.0 | \u2013 |"),
            std::string::npos)
      << md;
  const std::string html = ReadFileBytes(o.out_dir + "/index.html");
  const std::string sac = std::to_string(fixture_.sac_column_sweep);
  for (const std::string& want : std::vector<std::string>{
           "sweeps " + std::to_string(fixture_.table1_sweep) + " (table1-fixture), " + sac + " (sac30-fixture)",
        "sweep " + std::to_string(fixture_.table1_sweep) + ": <code>0123abcd</code>; sweep " + sac + ": unknown",
        "id=\"config-" + sac + "\"", "name: &quot;sac30-fixture&quot;", "the configs expand to 14 runs"}) {
    EXPECT_NE(html.find(want), std::string::npos) << want;
  }
}

TEST(ReportPivotingTest, PivotingSweepsGetTable2AndTheirCurvesInsteadOfTable1) {
  // Table 2 run as three sweeps, one per training set, reported together.
  storage::testing::TempDir dir;
  const std::string db = dir.File("pivoting.db");
  const testing::PivotingFixture f = testing::BuildPivotingFixture(db);
  ReportOptions o;
  o.db_path = db;
  o.sweeps = {f.pi_i_sweep, f.pi_es_sweep, f.pi_el_sweep};
  o.out_dir = dir.File("report");
  o.gnuplot = HaveGnuplot() ? "gnuplot" : "";
  // A Table 1 left by an earlier report into this directory must not pass for this one's.
  fs::create_directories(o.out_dir);
  ASSERT_TRUE(WriteTextFile(o.out_dir + "/table1.md", "stale\n").ok());
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();

  auto reader = storage::ResultReader::Open(db);
  ASSERT_TRUE(reader.ok());
  auto data = LoadSweeps(**reader, o.sweeps);
  ASSERT_TRUE(data.ok()) << data.status();
  const Table2 t = BuildTable2(*data);
  ASSERT_EQ(t.rows.size(), 3u);
  const std::string md = ReadFileBytes(o.out_dir + "/table2.md");
  EXPECT_EQ(md, Table2Markdown(t));
  EXPECT_EQ(ReadFileBytes(o.out_dir + "/table2.tex"), Table2Latex(t));
  EXPECT_EQ(ReadFileBytes(o.out_dir + "/table2.csv"), Table2Csv(t));
  EXPECT_NE(md.find("| pi_el | 0/1 | 0/1 | 0/1 | 0/1 | 1/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 12.0 ± – / 16 (n = 1 of 2) |"), std::string::npos) << md;
  for (const char* stale : {"table1.md", "table1.tex", "table1.csv"}) {
    EXPECT_FALSE(fs::exists(o.out_dir + "/" + stale)) << stale;
  }
  for (const char* file : {"pivoting_curves.gp", "plot.sh", "data/pivoting_curves_pi_i_bt-sac.dat",
                           "data/pivoting_curves_pi_es_bt-sac.dat", "data/pivoting_curves_pi_el_bt-sac.dat",
                           "convergence.md", "index.html"}) {
    EXPECT_TRUE(fs::is_regular_file(o.out_dir + "/" + file)) << file;
  }
  if (HaveGnuplot()) {
    EXPECT_EQ(CheckSvg(o.out_dir + "/pivoting_curves.svg"), "");
  }

  // The cut-short evaluation is a missing seed with its reason, like the failed one.
  const std::vector<std::string> want_notes = {
      "BT-SAC, n = 4, K = 3, training set pi_el: 1 of 2 seeds finished (seed 1 finished with 12 of 16 boxes "
      "evaluated)",
      "BT-SAC, n = 4, K = 3, training set pi_es: 1 of 2 seeds finished (seed 1 failed: worker lost)"};
  std::vector<std::string> notes = summary->notes;
  if (!HaveGnuplot()) notes.pop_back();  // "figures not rendered (no gnuplot given) ..."
  EXPECT_EQ(notes, want_notes);

  const std::string html = ReadFileBytes(o.out_dir + "/index.html");
  for (const char* want : {"<table id=\"table2\">", "Table 2: pivoting success per box", "Task</th><td>pivoting-sim",
                           "<td class=\"l\">Paper: pi_el</td>", "<td class=\"train\">2/2</td>",
                           "10.0 ± – / 16 (n = 1 of 2)", "BT-SAC (pi_es)", "<th>Successes</th>",
                           "seed 1 finished with 12 of 16 boxes evaluated", "<a href=\"table2.csv\">CSV</a>"}) {
    EXPECT_NE(html.find(want), std::string::npos) << want;
  }
  EXPECT_EQ(html.find("id=\"table1\""), std::string::npos);
}

}  // namespace
}  // namespace btrl::report
