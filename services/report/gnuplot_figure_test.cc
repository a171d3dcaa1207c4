// The gnuplot scripts on constructed figures, and gnuplot running them: a series without any
// finished seed is stated in its panel, a panel with nothing to draw still renders, and the
// convergence key appears only when something converged.
#include "services/report/gnuplot_figure.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "services/report/subprocess.h"
#include "storage/testing/temp_dir.h"

namespace btrl::report {
namespace {

CurveSeries Series(const std::string& method, int used, int expected, std::optional<int> convergence) {
  CurveSeries s;
  s.cell = {"obstacle2d", method, 5, 3, false};
  s.seeds_used = used;
  s.seeds_expected = expected;
  for (int i = 0; used > 0 && i <= 10; ++i) s.points.push_back({20 * i, used, 100.0 * i, 10.0});
  s.mean_convergence = convergence;
  return s;
}

FigureSpec Figure() {
  FigureSpec f{"fig4a", "Fig. 4a", "caption", {}};
  f.panels.push_back({"n = 5", "n5", {Series("bt-sac", 9, 10, 160), Series("sac", 0, 10, std::nullopt)}});
  f.panels.push_back({"n = 10", "n10", {Series("sac", 0, 10, std::nullopt)}});
  f.panels.push_back({"n = 20", "n20", {Series("sac", 3, 3, std::nullopt)}});
  return f;
}

TEST(GnuplotFigureTest, ScriptStatesMissingSeedsAndMarksConvergence) {
  const std::string gp = GnuplotScript(Figure(), "sweep 1 of x.db");
  EXPECT_NE(gp.find("title \"BT-SAC (n = 9 of 10 seeds)\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("set label 1 \"SAC: no finished seed (n = 0 of 10)\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("set arrow from 160, graph 0 to 160, graph 1 nohead dt 2"), std::string::npos);
  EXPECT_NE(gp.find("plot 2 notitle"), std::string::npos);  // n = 10 has nothing to draw
  // One convergence key entry: only the n = 5 panel has a converged series.
  size_t keys = 0;
  for (size_t at = gp.find("keyentry"); at != std::string::npos; at = gp.find("keyentry", at + 1)) ++keys;
  EXPECT_EQ(keys, 1u);
  EXPECT_NE(gp.find("set multiplot layout 1,3"), std::string::npos);
}

TEST(GnuplotFigureTest, GnuplotRendersEveryPanelEvenEmptyOnes) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)";
  }
  storage::testing::TempDir dir;
  auto w = WriteGnuplotFigure(Figure(), dir.path(), "test");
  ASSERT_TRUE(w.ok()) << w.status();
  EXPECT_EQ(w->data_files.size(), 2u);  // the series without points have no data file
  auto code = RunProgram({"gnuplot", w->script}, dir.path(), dir.File("gnuplot.log"));
  ASSERT_TRUE(code.ok()) << code.status();
  EXPECT_EQ(*code, 0) << storage::testing::ReadFileBytes(dir.File("gnuplot.log"));
  EXPECT_GT(std::filesystem::file_size(dir.File("fig4a.svg")), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir.File("fig4a.png")), 1000u);
}

TEST(RunProgramTest, TellsAMissingProgramFromAFailingOne) {
  storage::testing::TempDir dir;
  auto missing = RunProgram({"/nonexistent/program"}, dir.path(), dir.File("log"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  auto fails = RunProgram({"sh", "-c", "echo out; echo err >&2; exit 3"}, dir.path(), dir.File("log"));
  ASSERT_TRUE(fails.ok()) << fails.status();
  EXPECT_EQ(*fails, 3);
  EXPECT_EQ(storage::testing::ReadFileBytes(dir.File("log")), "out\nerr\n");
  auto in_dir = RunProgram({"sh", "-c", "pwd > here"}, dir.path(), dir.File("log"));
  ASSERT_TRUE(in_dir.ok());
  EXPECT_EQ(*in_dir, 0);
  EXPECT_EQ(storage::testing::ReadFileBytes(dir.File("here")),
            std::filesystem::canonical(dir.path()).string() + "\n");
}

}  // namespace
}  // namespace btrl::report
