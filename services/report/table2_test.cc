// Table 2 (the pivoting success matrix) on the pivoting fixture database
// (testing/report_fixture.h has every outcome), with exact Markdown, LaTeX and CSV text.
#include "services/report/table2.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "services/report/learning_curves.h"
#include "services/report/sweep_data.h"
#include "services/report/testing/report_fixture.h"
#include "storage/result_reader.h"
#include "storage/testing/temp_dir.h"

namespace btrl::report {
namespace {

class Table2Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new storage::testing::TempDir();
    fixture_ = testing::BuildPivotingFixture(dir_->File("pivoting.db"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    auto r = storage::ResultReader::Open(dir_->File("pivoting.db"));
    ASSERT_TRUE(r.ok()) << r.status();
    reader_ = std::move(*r);
  }
  SweepData Load(const std::vector<int64_t>& sweeps) {
    auto d = LoadSweeps(*reader_, sweeps);
    BTRL_CHECK(d.ok()) << d.status();
    return std::move(*d);
  }

  static storage::testing::TempDir* dir_;
  static testing::PivotingFixture fixture_;
  std::unique_ptr<storage::ResultReader> reader_;
};

storage::testing::TempDir* Table2Test::dir_ = nullptr;
testing::PivotingFixture Table2Test::fixture_;

constexpr const char* kHeader =
    "| Training set / box [cm] | 12.2 | 12.5 | 12.8 | 13.0 | 14.0 | 14.5 | 14.7 | 15.2 | 15.5 | 15.7 | 16.5 | "
    "17.0 | 17.8 | 18.6 | 19.5 | 20.5 | Boxes succeeded |\n"
    "| :--- | :---: | :---: | :---: | :---: | :---: | :---: | :---: | :---: | :---: | :---: | :---: | :---: | "
    ":---: | :---: | :---: | :---: | ---: |\n";

TEST_F(Table2Test, MarkdownCountsFinishedRunsPerBoxAndSaysWhichSeedsAreMissing) {
  // pi_i: 2 seeds finished; pi_es: seed 1 failed, so its row is over 1 run and says so.
  const Table2 t = BuildTable2(Load({fixture_.pi_i_sweep, fixture_.pi_es_sweep}));
  EXPECT_EQ(Table2Markdown(t),
            std::string(kHeader) +
                "| pi_i | **2/2** | 0/2 | 2/2 | 2/2 | 2/2 | 2/2 | **2/2** | 2/2 | 2/2 | 2/2 | 2/2 | **2/2** | 2/2 | "
                "2/2 | 2/2 | **1/2** | 14.5 ± 0.7 / 16 |\n"
                "| pi_es | **1/1** | **1/1** | **1/1** | **1/1** | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | 0/1 | 0/1 | "
                "0/1 | 0/1 | 0/1 | 0/1 | 10.0 ± – / 16 (n = 1 of 2) |\n"
                "| *Paper: pi_i* | **✓** | ✓ | ✓ | ✓ | ✓ | ✓ | **✓** | ✓ | ✓ | ✓ | ✓ | **✓** | ✓ | ✓ | ✓ | **✓** | "
                "*16 / 16* |\n"
                "| *Paper: pi_es* | **✓** | **✓** | **✓** | **✓** | ✓ | ✓ | ✓ | ✓ | ✓ | ✓ | ✓ | ✗ | ✗ | ✗ | ✗ | ✗ | "
                "*11 / 16* |\n");
}

TEST_F(Table2Test, RowsFollowThePapersOrderWhateverTheSweepOrder) {
  const Table2 t = BuildTable2(Load({fixture_.pi_el_sweep, fixture_.pi_es_sweep, fixture_.pi_i_sweep}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.task, "pivoting-sim");
  EXPECT_FALSE(t.show_method);
  EXPECT_EQ(t.rows[0].training_set, "pi_i");
  EXPECT_EQ(t.rows[1].training_set, "pi_es");
  EXPECT_EQ(t.rows[2].training_set, "pi_el");
  // The paper's pi_el row: fails 12.2, 12.5 and 13.0 cm only.
  ASSERT_TRUE(t.rows[2].paper.has_value());
  EXPECT_EQ(std::count(t.rows[2].paper->begin(), t.rows[2].paper->end(), true), 13);
  EXPECT_FALSE((*t.rows[2].paper)[0]);
  EXPECT_FALSE((*t.rows[2].paper)[1]);
  EXPECT_TRUE((*t.rows[2].paper)[2]);
  EXPECT_FALSE((*t.rows[2].paper)[3]);
}

TEST_F(Table2Test, AnEvaluationCutShortIsAMissingSeedNotAFailure) {
  // pi_el seed 1 is "finished" with 12 of 16 validation rows, all successes: it is neither counted
  // on its 12 boxes nor as failing the other 4.
  const SweepData d = Load({fixture_.pi_el_sweep});
  const Table2 t = BuildTable2(d);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(Table2Markdown(t),
            std::string(kHeader) +
                "| pi_el | 0/1 | 0/1 | 0/1 | 0/1 | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | 1/1 | **1/1** | "
                "**1/1** | **1/1** | **1/1** | 12.0 ± – / 16 (n = 1 of 2) |\n"
                "| *Paper: pi_el* | ✗ | ✗ | ✓ | ✗ | ✓ | ✓ | ✓ | ✓ | ✓ | ✓ | ✓ | ✓ | **✓** | **✓** | **✓** | **✓** | "
                "*13 / 16* |\n");
  const std::vector<const RunData*> runs = d.RunsOf(d.Cells().front());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]->evaluation_problem, "");
  EXPECT_TRUE(BoxSuccesses(*runs[0]).has_value());
  EXPECT_EQ(runs[1]->evaluation_problem, "finished with 12 of 16 boxes evaluated");
  EXPECT_FALSE(BoxSuccesses(*runs[1]).has_value());
}

TEST_F(Table2Test, TrainingSetComesFromStoredContextsOrTheConfigDefault) {
  const SweepData d = Load({fixture_.pi_i_sweep, fixture_.pi_es_sweep, fixture_.pi_el_sweep});
  // pi_i's runs have no stored contexts and its config no training_set: the default, pi_i.
  for (const RunData& r : d.runs) {
    const std::string want = r.info.record.sweep_id == fixture_.pi_i_sweep    ? "pi_i"
                             : r.info.record.sweep_id == fixture_.pi_es_sweep ? "pi_es"
                                                                              : "pi_el";
    EXPECT_EQ(r.cell.training_set, want) << r.info.id;
  }
  EXPECT_EQ(d.ExpectedSeeds(d.runs.front().cell), 2);
  EXPECT_EQ(CellTitle(d.runs.front().cell), "BT-SAC, n = 4, K = 3, training set pi_i");
}

TEST_F(Table2Test, LatexShadesTrainingBoxesAndMarksThePapersRows) {
  const Table2 t = BuildTable2(Load({fixture_.pi_i_sweep, fixture_.pi_es_sweep}));
  const std::string g = "\\cellcolor{green!25}";
  EXPECT_EQ(Table2Latex(t),
            "% Table 2 (btrl report): per box, runs that succeeded / runs finished; shaded: the training boxes;\n"
            "% last column: boxes succeeded per run, mean $\\pm$ sample std over finished runs. Below: the paper's\n"
            "% rows (\\cmark success, \\xmark failure). Needs \\usepackage{booktabs}, \\usepackage[table]{xcolor} and\n"
            "% \\usepackage{pifont} \\newcommand{\\cmark}{\\ding{51}} \\newcommand{\\xmark}{\\ding{55}}.\n"
            "\\begin{tabular}{lccccccccccccccccr}\n"
            "\\toprule\n"
            " & \\multicolumn{16}{c}{\\textbf{Box length [cm]}} & \\\\\n"
            "\\cmidrule(lr){2-17}\n"
            "Training set & 12.2 & 12.5 & 12.8 & 13.0 & 14.0 & 14.5 & 14.7 & 15.2 & 15.5 & 15.7 & 16.5 & 17.0 & 17.8 & "
            "18.6 & 19.5 & 20.5 & Boxes succeeded \\\\\n"
            "\\midrule\n"
            "$\\pi_{i}$ & " + g + "2/2 & 0/2 & 2/2 & 2/2 & 2/2 & 2/2 & " + g + "2/2 & 2/2 & 2/2 & 2/2 & 2/2 & " + g +
                "2/2 & 2/2 & 2/2 & 2/2 & " + g + "1/2 & 14.5 $\\pm$ 0.7 / 16 \\\\\n"
            "$\\pi_{es}$ & " + g + "1/1 & " + g + "1/1 & " + g + "1/1 & " + g +
                "1/1 & 1/1 & 1/1 & 1/1 & 1/1 & 1/1 & 1/1 & 0/1 & 0/1 & 0/1 & 0/1 & 0/1 & 0/1 & "
                "10.0 $\\pm$ -- / 16 ($n = 1$ of 2) \\\\\n"
            "\\midrule\n"
            "\\textit{Paper} $\\pi_{i}$ & " + g + "\\cmark & \\cmark & \\cmark & \\cmark & \\cmark & \\cmark & " + g +
                "\\cmark & \\cmark & \\cmark & \\cmark & \\cmark & " + g + "\\cmark & \\cmark & \\cmark & \\cmark & " + g +
                "\\cmark & 16 / 16 \\\\\n"
            "\\textit{Paper} $\\pi_{es}$ & " + g + "\\cmark & " + g + "\\cmark & " + g + "\\cmark & " + g +
                "\\cmark & \\cmark & \\cmark & \\cmark & \\cmark & \\cmark & \\cmark & \\cmark & \\xmark & \\xmark & "
                "\\xmark & \\xmark & \\xmark & 11 / 16 \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n");
}

TEST_F(Table2Test, CsvIsOneExactRowPerTrainingSetAndBox) {
  const Table2 t = BuildTable2(Load({fixture_.pi_i_sweep, fixture_.pi_es_sweep}));
  const char* const pi_i[] = {"pi_i,12.2,2,2,1,1,2,bt-sac", "pi_i,12.5,0,2,0,1,2,bt-sac",
                              "pi_i,12.8,2,2,0,1,2,bt-sac", "pi_i,13,2,2,0,1,2,bt-sac",
                              "pi_i,14,2,2,0,1,2,bt-sac",   "pi_i,14.5,2,2,0,1,2,bt-sac",
                              "pi_i,14.7,2,2,1,1,2,bt-sac", "pi_i,15.2,2,2,0,1,2,bt-sac",
                              "pi_i,15.5,2,2,0,1,2,bt-sac", "pi_i,15.7,2,2,0,1,2,bt-sac",
                              "pi_i,16.5,2,2,0,1,2,bt-sac", "pi_i,17,2,2,1,1,2,bt-sac",
                              "pi_i,17.8,2,2,0,1,2,bt-sac", "pi_i,18.6,2,2,0,1,2,bt-sac",
                              "pi_i,19.5,2,2,0,1,2,bt-sac", "pi_i,20.5,1,2,1,1,2,bt-sac"};
  const char* const pi_es[] = {"pi_es,12.2,1,1,1,1,2,bt-sac", "pi_es,12.5,1,1,1,1,2,bt-sac",
                               "pi_es,12.8,1,1,1,1,2,bt-sac", "pi_es,13,1,1,1,1,2,bt-sac",
                               "pi_es,14,1,1,0,1,2,bt-sac",   "pi_es,14.5,1,1,0,1,2,bt-sac",
                               "pi_es,14.7,1,1,0,1,2,bt-sac", "pi_es,15.2,1,1,0,1,2,bt-sac",
                               "pi_es,15.5,1,1,0,1,2,bt-sac", "pi_es,15.7,1,1,0,1,2,bt-sac",
                               "pi_es,16.5,0,1,0,1,2,bt-sac", "pi_es,17,0,1,0,0,2,bt-sac",
                               "pi_es,17.8,0,1,0,0,2,bt-sac", "pi_es,18.6,0,1,0,0,2,bt-sac",
                               "pi_es,19.5,0,1,0,0,2,bt-sac", "pi_es,20.5,0,1,0,0,2,bt-sac"};
  std::string want = "training_set,box_cm,successes,runs,is_training_box,paper_success,runs_expected,method\n";
  for (const char* row : pi_i) want += std::string(row) + "\n";
  for (const char* row : pi_es) want += std::string(row) + "\n";
  EXPECT_EQ(Table2Csv(t), want);
}

TEST_F(Table2Test, PivotingCurvesHaveOnePanelPerTrainingSet) {
  const std::vector<FigureSpec> figures =
      PlanFigures(Load({fixture_.pi_el_sweep, fixture_.pi_i_sweep, fixture_.pi_es_sweep}));
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_EQ(figures[0].stem, "pivoting_curves");
  ASSERT_EQ(figures[0].panels.size(), 3u);
  EXPECT_EQ(figures[0].panels[0].title, "training set pi_i");
  EXPECT_EQ(figures[0].panels[1].slug, "pi_es");
  ASSERT_EQ(figures[0].panels[1].series.size(), 1u);
  EXPECT_EQ(figures[0].panels[1].series[0].seeds_used, 1);  // the failed seed has no curve here
  EXPECT_EQ(figures[0].panels[1].series[0].seeds_expected, 2);
  // Nor does the run whose evaluation was cut short, though it has a whole curve.
  ASSERT_EQ(figures[0].panels[2].series.size(), 1u);
  EXPECT_EQ(figures[0].panels[2].series[0].seeds_used, 1);
  EXPECT_EQ(figures[0].panels[0].series[0].seeds_used, 2);
}

TEST(Table2Format, BoxesInCentimetresWithOneDecimal) {
  EXPECT_EQ(BoxCm(0), "12.2");
  EXPECT_EQ(BoxCm(5), "14.5");
  EXPECT_EQ(BoxCm(15), "20.5");
}

}  // namespace
}  // namespace btrl::report
