// Table 1, the sweep model behind it and the convergence table, on the fixture database
// (testing/report_fixture.h has every number), with exact Markdown, LaTeX and CSV text.
#include "services/report/table1.h"

#include <gtest/gtest.h>

#include "services/report/convergence_table.h"
#include "services/report/learning_curves.h"
#include "services/report/sweep_data.h"
#include "services/report/testing/report_fixture.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/testing/temp_dir.h"

namespace btrl::report {
namespace {

// The fixture database is built once (its synchronous writes take most of a second).
class Table1Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new storage::testing::TempDir();
    fixture_ = testing::BuildReportFixture(dir_->File("fixture.db"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    auto r = storage::ResultReader::Open(dir_->File("fixture.db"));
    ASSERT_TRUE(r.ok()) << r.status();
    reader_ = std::move(*r);
  }
  SweepData Load(int64_t sweep) {
    auto d = LoadSweep(*reader_, sweep);
    BTRL_CHECK(d.ok()) << d.status();
    return std::move(*d);
  }

  static storage::testing::TempDir* dir_;
  static testing::ReportFixture fixture_;
  std::unique_ptr<storage::ResultReader> reader_;
};

storage::testing::TempDir* Table1Test::dir_ = nullptr;
testing::ReportFixture Table1Test::fixture_;

TEST_F(Table1Test, MarkdownHasThePapersLayoutAndSaysWhichSeedsAreMissing) {
  const Table1 t = BuildTable1(Load(fixture_.table1_sweep));
  EXPECT_EQ(Table1Markdown(t),
            "| # contexts | Reward BT-SAC | Reward SAC | Reward BT-BO | # collisions BT-SAC | # collisions SAC | "
            "# collisions BT-BO |\n"
            "| :--- | ---: | ---: | ---: | ---: | ---: | ---: |\n"
            "| 1 | 1100 ± 100 | 750 ± 180 | – | 2.0 ± 1.0 | 3.7 ± 0.6 | – |\n"
            "| 5 | 1520 ± 28 (n = 2 of 3) | 1430 ± 42 (n = 2 of 3) | – | 0.5 ± 0.7 (n = 2 of 3) | "
            "1.0 ± 0.0 (n = 2 of 3) | – |\n"
            "| *Trained on validation set* | *1590 ± 10* | *–* | *1612 ± 2* | *0.0 ± 0.0* | *–* | *0.0 ± 0.0* |\n");
}

TEST_F(Table1Test, LatexUsesBooktabsRules) {
  const Table1 t = BuildTable1(Load(fixture_.table1_sweep));
  EXPECT_EQ(Table1Latex(t),
            "% Table 1 (btrl report): mean $\\pm$ sample std over seeds. Needs \\usepackage{booktabs}.\n"
            "\\begin{tabular}{lcccccc}\n"
            "\\toprule\n"
            " & \\multicolumn{3}{c}{\\textbf{Reward}} & \\multicolumn{3}{c}{\\textbf{\\# collisions}} \\\\\n"
            "\\cmidrule(lr){2-4} \\cmidrule(lr){5-7}\n"
            "\\# contexts & BT-SAC & SAC & BT-BO & BT-SAC & SAC & BT-BO \\\\\n"
            "\\midrule\n"
            "1 & 1100 $\\pm$ 100 & 750 $\\pm$ 180 & -- & 2.0 $\\pm$ 1.0 & 3.7 $\\pm$ 0.6 & -- \\\\\n"
            "5 & 1520 $\\pm$ 28 ($n = 2$ of 3) & 1430 $\\pm$ 42 ($n = 2$ of 3) & -- & 0.5 $\\pm$ 0.7 ($n = 2$ of 3) & "
            "1.0 $\\pm$ 0.0 ($n = 2$ of 3) & -- \\\\\n"
            "\\midrule\n"
            "\\textit{Trained on validation set} & \\textit{1590 $\\pm$ 10} & \\textit{--} & \\textit{1612 $\\pm$ 2} & "
            "\\textit{0.0 $\\pm$ 0.0} & \\textit{--} & \\textit{0.0 $\\pm$ 0.0} \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n");
}

TEST_F(Table1Test, CsvIsOneExactRowPerCell) {
  const Table1 t = BuildTable1(Load(fixture_.table1_sweep));
  EXPECT_EQ(Table1Csv(t),
            "task,num_actions,num_contexts,trained_on_validation,method,seeds_finished,seeds_expected,"
            "reward_mean,reward_std,collisions_mean,collisions_std\n"
            "obstacle2d,3,1,0,bt-sac,3,3,1100,100,2,1\n"
            "obstacle2d,3,1,0,sac,3,3,750,180.27756377319946,3.6666666666666665,0.5773502691896258\n"
            "obstacle2d,3,1,0,bt-bo,0,0,,,,\n"
            "obstacle2d,3,5,0,bt-sac,2,3,1520,28.284271247461902,0.5,0.7071067811865476\n"
            "obstacle2d,3,5,0,sac,2,3,1430,42.42640687119285,1,0\n"
            "obstacle2d,3,5,0,bt-bo,0,0,,,,\n"
            "obstacle2d,3,4,1,bt-sac,3,3,1590,10,0,0\n"
            "obstacle2d,3,4,1,sac,0,0,,,,\n"
            "obstacle2d,3,4,1,bt-bo,3,3,1612,2,0,0\n");
}

TEST_F(Table1Test, SeveralKGiveAKColumn) {
  const Table1 t = BuildTable1(Load(fixture_.fig4b_sweep));
  EXPECT_TRUE(t.show_k);
  EXPECT_EQ(Table1Markdown(t),
            "| K | # contexts | Reward BT-SAC | Reward BT-SAC (episode-based) | # collisions BT-SAC | "
            "# collisions BT-SAC (episode-based) |\n"
            "| :--- | :--- | ---: | ---: | ---: | ---: |\n"
            "| 3 | 4 | 1305 ± 7 | 905 ± 7 | 0.0 ± 0.0 | 1.0 ± 0.0 |\n"
            "| 4 | 4 | 1255 ± 7 | 705 ± 7 | 0.0 ± 0.0 | 2.0 ± 0.0 |\n");
}

TEST_F(Table1Test, MeansAndStdsAgreeWithTheValidationAggregatesView) {
  const Table1 t = BuildTable1(Load(fixture_.table1_sweep));
  auto view = reader_->Aggregates({.sweep = fixture_.table1_sweep});
  ASSERT_TRUE(view.ok()) << view.status();
  int compared = 0;
  for (const storage::ValidationAggregate& a : *view) {
    for (const Table1Row& r : t.rows) {
      if (r.num_contexts != a.num_contexts || r.num_actions != a.num_actions) continue;
      for (const Table1Cell& c : r.cells) {
        if (c.method != a.method) continue;
        ASSERT_TRUE(c.reward.mean.has_value());
        EXPECT_NEAR(*c.reward.mean, a.mean_return, 1e-9) << a.method << " n=" << a.num_contexts;
        EXPECT_EQ(c.reward.std.has_value(), a.std_return.has_value());
        if (a.std_return) {
          EXPECT_NEAR(*c.reward.std, *a.std_return, 1e-9);
        }
        EXPECT_NEAR(*c.collisions.mean, a.mean_collisions, 1e-12);
        EXPECT_EQ(c.reward.finished, a.n_seeds);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 5);  // bt-sac and sac at n = 1, 5, and bt-sac on the validation set
}

TEST(Table1ValidationSweepTest, ASweepTrainedOnTheValidationSetExpectsValidationRows) {
  // training_set "validation": every cell of the sweep is a "trained on the validation set" row,
  // expected before any of its runs exists, and a run whose context sets match lands in it.
  storage::testing::TempDir dir;
  int64_t sweep = 0;
  {
    auto store = storage::ResultStore::Open(dir.File("v.db"));
    ASSERT_TRUE(store.ok()) << store.status();
    auto id = (*store)->CreateSweep("table1-validation",
                                    "task: \"obstacle2d\" methods: [\"bt-sac\", \"sac\", \"bt-bo\"] "
                                    "num_contexts: [20] training_set: \"validation\" num_seeds: 2");
    ASSERT_TRUE(id.ok()) << id.status();
    sweep = *id;
    auto run = (*store)->FindOrCreateRun({sweep, "obstacle2d", "bt-bo", 20, 3, 0, 0, "{}"});
    ASSERT_TRUE(run.ok()) << run.status();
    const std::vector<std::vector<double>> contexts(20, std::vector<double>{0.2, 0.1, 0.4});
    ASSERT_TRUE((*store)->SetContexts(*run, storage::ContextSetKind::kTraining, contexts).ok());
    ASSERT_TRUE((*store)->SetContexts(*run, storage::ContextSetKind::kValidation, contexts).ok());
  }
  auto reader = storage::ResultReader::Open(dir.File("v.db"));
  ASSERT_TRUE(reader.ok()) << reader.status();
  auto d = LoadSweep(**reader, sweep);
  ASSERT_TRUE(d.ok()) << d.status();
  ASSERT_EQ(d->expected_cells.size(), 3u);
  for (const CellKey& c : d->expected_cells) EXPECT_TRUE(c.on_validation) << c.method;
  ASSERT_EQ(d->runs.size(), 1u);
  EXPECT_TRUE(d->runs[0].cell.on_validation);
  EXPECT_EQ(d->Cells().size(), 3u) << "the run is one of the expected cells, not a fourth";
  const Table1 t = BuildTable1(*d);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_TRUE(t.rows[0].on_validation);
  EXPECT_EQ(t.methods, (std::vector<std::string>{"bt-sac", "sac", "bt-bo"}));
}

TEST(FormatStatTest, RoundsLikeThePaperAndNeverPrintsMinusZero) {
  EXPECT_EQ(FormatStat(SummarizeSeeds({1162.6, 1163.4}, 2), 0), "1163 ± 1");
  EXPECT_EQ(FormatStat(SummarizeSeeds({-0.2, 0.1}, 2), 0), "0 ± 0");
  EXPECT_EQ(FormatStat(SummarizeSeeds({5.0}, 1), 1), "5.0 ± –");
  EXPECT_EQ(FormatStat(SummarizeSeeds({}, 10), 1), "– (n = 0 of 10)");
  EXPECT_EQ(FormatStat(SummarizeSeeds({}, 0), 1), "–");
  EXPECT_EQ(FormatStat(SummarizeSeeds({}, 10), 1, /*latex=*/true), "-- ($n = 0$ of 10)");
}

TEST(Table1EmptyTest, ASweepWithoutRunsSaysSo) {
  const Table1 t = BuildTable1(SweepData{});
  EXPECT_EQ(Table1Markdown(t), "(this sweep has no runs)\n");
  EXPECT_EQ(Table1Latex(t), "% Table 1 (btrl report): this sweep has no runs.\n");
  EXPECT_EQ(Table1Csv(t),
            "task,num_actions,num_contexts,trained_on_validation,method,seeds_finished,seeds_expected,"
            "reward_mean,reward_std,collisions_mean,collisions_std\n");
}

TEST_F(Table1Test, SweepDataClassifiesRunsAndFindsTheCommit) {
  const SweepData d = Load(fixture_.table1_sweep);
  ASSERT_EQ(d.sweeps.size(), 1u);
  EXPECT_EQ(d.sweeps[0].commit, "0123abcd");
  EXPECT_EQ(d.sweeps[0].expected_runs, 12);
  ASSERT_TRUE(d.sweeps[0].config.has_value()) << d.sweeps[0].config_problem;
  EXPECT_EQ(d.expected_cells.size(), 4u);  // {bt-sac, sac} x {1, 5}
  int by_contexts = 0, by_name = 0;
  for (const RunData& r : d.runs) {
    if (r.info.record.method == "bt-sac" && r.info.record.num_contexts == 4) {
      EXPECT_TRUE(r.cell.on_validation);
      ++by_contexts;
    }
    if (r.info.record.method == "bt-bo-on-validation") {
      EXPECT_TRUE(r.cell.on_validation);
      EXPECT_EQ(r.cell.method, "bt-bo");
      EXPECT_FALSE(r.curve.size());
      ++by_name;
    }
    if (r.info.record.num_contexts != 4) {
      EXPECT_FALSE(r.cell.on_validation) << r.info.record.method;
    }
  }
  EXPECT_EQ(by_contexts, 3);
  EXPECT_EQ(by_name, 3);
  // The failed seed counts as expected but has no result.
  const CellKey bt5{"obstacle2d", "bt-sac", 5, 3, false};
  EXPECT_EQ(d.ExpectedSeeds(bt5), 3);
  ASSERT_EQ(d.RunsOf(bt5).size(), 3u);
  EXPECT_EQ(d.RunsOf(bt5)[2]->info.status, "failed");
  EXPECT_FALSE(d.RunsOf(bt5)[2]->validation.has_value());
}

TEST_F(Table1Test, UnknownSweepIsNotFound) {
  auto d = LoadSweep(*reader_, 99);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(d.status().message(), "sweep 99 does not exist");
}

TEST_F(Table1Test, CurvesAverageOnlyFinishedSeedsAndCountTheMissingOnes) {
  const SweepData d = Load(fixture_.table1_sweep);
  const CurveSeries s = BuildCurveSeries(d, {"obstacle2d", "bt-sac", 5, 3, false});
  EXPECT_EQ(s.seeds_used, 2);  // the failed seed's partial curve is left out
  EXPECT_EQ(s.seeds_expected, 3);
  ASSERT_EQ(s.points.size(), 21u);
  EXPECT_EQ(s.points[5].episode, 100);
  // Episode 100: seed 0 at its plateau 1000, seed 1 at 100 + 910 * 100 / 120.
  const double seed1 = 100 + 910.0 * 100 / 120;
  EXPECT_DOUBLE_EQ(s.points[5].mean, (1000 + seed1) / 2);
  EXPECT_EQ(s.points[5].n_seeds, 2);
  ASSERT_EQ(s.seed_convergence.size(), 2u);
  EXPECT_EQ(s.seed_convergence[0], 260);
  EXPECT_EQ(s.seed_convergence[1], 280);
}

TEST_F(Table1Test, ConvergenceTableCountsSeedsThatNeverConverged) {
  const auto figures = PlanFigures(Load(fixture_.table1_sweep));
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_EQ(figures[0].stem, "fig4a");
  ASSERT_EQ(figures[0].panels.size(), 2u);
  EXPECT_EQ(figures[0].panels[0].title, "n = 1");
  EXPECT_EQ(figures[0].panels[1].title, "n = 5");
  EXPECT_EQ(ConvergenceMarkdown(BuildConvergenceTable(figures)),
            "| Method | K | # contexts | Seeds | Convergence of the mean curve | Per seed (mean ± std) | "
            "Seeds converged |\n"
            "| :--- | ---: | ---: | ---: | ---: | ---: | ---: |\n"
            "| BT-SAC | 3 | 1 | 3 | 300 | 280 ± 20 | 3 of 3 |\n"
            "| SAC | 3 | 1 | 3 | not converged | 380 ± 28 | 2 of 3 |\n"
            "| BT-SAC | 3 | 5 | 2 of 3 | 280 | 270 ± 14 | 2 of 2 |\n"
            "| SAC | 3 | 5 | 2 of 3 | 400 | 380 ± 28 | 2 of 2 |\n");
}

TEST_F(Table1Test, Fig4bHasOnePanelPerKWithStepAndEpisodeBased) {
  const auto figures = PlanFigures(Load(fixture_.fig4b_sweep));
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_EQ(figures[0].stem, "fig4b");
  ASSERT_EQ(figures[0].panels.size(), 2u);
  EXPECT_EQ(figures[0].panels[1].title, "K = 4");
  ASSERT_EQ(figures[0].panels[1].series.size(), 2u);
  EXPECT_EQ(figures[0].panels[1].series[0].cell.method, "bt-sac");
  EXPECT_EQ(figures[0].panels[1].series[1].cell.method, "bt-sac-episode");
}

}  // namespace
}  // namespace btrl::report
