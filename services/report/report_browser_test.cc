// index.html as a reader sees it: rendered by headless Chromium (Debian's `chromium`), once to
// dump the DOM after load and once to take a screenshot at the same window size. The DOM must
// hold Table 1 and one loaded <img> per figure (the page's load script marks them, see
// index_html.h); the screenshot must not be blank, and the regions where the DOM says Table 1
// and each figure are must be drawn on (text and curves, not a white or uniform box).
// The pivoting report's Table 2 likewise, with its shaded training boxes on screen.
// Skips, saying so, when chromium or gnuplot is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "services/report/report.h"
#include "services/report/testing/png_image.h"
#include "services/report/testing/report_fixture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::report {
namespace {

namespace fs = std::filesystem;
using storage::testing::ReadFileBytes;

constexpr int kWidth = 1400, kHeight = 2600;

bool OnPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// The chromium command line: headless, as root (no sandbox), no network side traffic, a fresh
// profile, a fixed window and scale so the DOM's coordinates are screenshot pixels.
std::string Chromium(const std::string& profile, const std::string& what, const std::string& url) {
  std::ostringstream c;
  c << "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
    << " --disable-background-networking --disable-component-update --disable-sync"
    << " --disable-extensions --hide-scrollbars --force-device-scale-factor=1"
    << " --user-data-dir=" << profile << " --window-size=" << kWidth << "," << kHeight
    << " --virtual-time-budget=10000 " << what << " " << url;
  return c.str();
}

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

bool ParseRect(const std::string& tag, Rect* r) {
  std::smatch m;
  static const std::regex kRect("data-rect=\"(-?\\d+),(-?\\d+),(\\d+),(\\d+)\"");
  if (!std::regex_search(tag, m, kRect)) return false;
  *r = {std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
  return true;
}

TEST(ReportBrowserTest, IndexShowsTheTableAndEveryFigure) {
  if (!OnPath("chromium")) GTEST_SKIP() << "chromium is not installed (deploy/install-deps.sh installs it)";
  if (!OnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)";
  storage::testing::TempDir dir;
  const testing::ReportFixture fixture = testing::BuildReportFixture(dir.File("fixture.db"));
  ReportOptions o;
  o.db_path = dir.File("fixture.db");
  o.sweeps = {fixture.table1_sweep};
  o.out_dir = dir.File("report");
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();
  const std::string url = "file://" + fs::absolute(o.out_dir + "/index.html").string();

  // 1. The DOM after load.
  const std::string dom_path = dir.File("dom.html"), log = dir.File("chromium.log");
  ASSERT_EQ(std::system((Chromium(dir.File("profile-dom"), "--dump-dom", url) + " >" + dom_path + " 2>" + log).c_str()), 0)
      << ReadFileBytes(log);
  const std::string dom = ReadFileBytes(dom_path);
  ASSERT_NE(dom.find("<table id=\"table1\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("1520 ± 28 (n = 2 of 3)"), std::string::npos);
  EXPECT_NE(dom.find("data-images-loaded=\"1/1\""), std::string::npos)
      << "every figure must load (fig4a.svg)";
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<table id=\"table1\"[^>]*>"))) << "no Table 1";
  Rect table;
  ASSERT_TRUE(ParseRect(m.str(), &table)) << m.str();
  std::vector<std::pair<std::string, Rect>> images;
  static const std::regex kImg("<img[^>]*>");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), kImg); it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    EXPECT_NE(tag.find("data-loaded=\"true\""), std::string::npos) << tag;
    Rect r;
    ASSERT_TRUE(ParseRect(tag, &r)) << tag;
    images.emplace_back(tag, r);
  }
  ASSERT_EQ(images.size(), 1u);

  // 2. The screenshot at the same window size.
  const std::string shot = dir.File("shot.png");
  ASSERT_EQ(std::system((Chromium(dir.File("profile-shot"), "--screenshot=" + shot, url) + " >>" + log + " 2>&1").c_str()),
            0)
      << ReadFileBytes(log);
  testing::RgbaImage image;
  std::string error;
  ASSERT_TRUE(testing::ReadPng(shot, &image, &error)) << error;
  ASSERT_EQ(image.width, kWidth);
  ASSERT_EQ(image.height, kHeight);
  const testing::InkStats page = testing::Ink(image, 0, 0, image.width, image.height);
  EXPECT_GT(page.ink_fraction, 0.01) << "the page renders (nearly) blank";

  auto expect_drawn = [&](const std::string& what, const Rect& r, double min_ink, int min_colors) {
    ASSERT_GT(r.w, 100) << what;
    ASSERT_GT(r.h, 50) << what;
    ASSERT_LE(r.y + r.h, kHeight) << what << " is below the screenshot; raise kHeight";
    const testing::InkStats s = testing::Ink(image, r.x, r.y, r.w, r.h);
    EXPECT_GT(s.ink_fraction, min_ink) << what << " at " << r.x << "," << r.y << " " << r.w << "x" << r.h;
    EXPECT_GT(s.distinct_colors, min_colors) << what;
  };
  expect_drawn("Table 1", table, 0.03, 10);
  for (const auto& [tag, r] : images) {
    expect_drawn(tag, r, 0.03, 20);
    // The figure's own colours (BT-SAC blue, SAC red) are on screen where the image is.
    int blue = 0, red = 0;
    for (int y = r.y; y < r.y + r.h; ++y) {
      for (int x = r.x; x < r.x + r.w; ++x) {
        const uint8_t* p = image.At(x, y);
        blue += p[2] > 150 && p[0] < 80;
        red += p[0] > 180 && p[1] < 80 && p[2] < 80;
      }
    }
    EXPECT_GT(blue, 200) << "no BT-SAC curve visible";
    EXPECT_GT(red, 200) << "no SAC curve visible";
  }
}

TEST(ReportBrowserTest, PivotingIndexShowsTable2WithItsTrainingBoxesShaded) {
  if (!OnPath("chromium")) GTEST_SKIP() << "chromium is not installed (deploy/install-deps.sh installs it)";
  if (!OnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)";
  storage::testing::TempDir dir;
  const testing::PivotingFixture fixture = testing::BuildPivotingFixture(dir.File("pivoting.db"));
  ReportOptions o;
  o.db_path = dir.File("pivoting.db");
  o.sweeps = {fixture.pi_i_sweep, fixture.pi_es_sweep, fixture.pi_el_sweep};
  o.out_dir = dir.File("report");
  auto summary = WriteReport(o);
  ASSERT_TRUE(summary.ok()) << summary.status();
  const std::string url = "file://" + fs::absolute(o.out_dir + "/index.html").string();

  const std::string dom_path = dir.File("dom.html"), log = dir.File("chromium.log");
  ASSERT_EQ(std::system((Chromium(dir.File("profile-dom"), "--dump-dom", url) + " >" + dom_path + " 2>" + log).c_str()), 0)
      << ReadFileBytes(log);
  const std::string dom = ReadFileBytes(dom_path);
  EXPECT_EQ(dom.find("<table id=\"table1\""), std::string::npos);
  EXPECT_NE(dom.find("data-images-loaded=\"1/1\""), std::string::npos) << "the pivoting curves must load";
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<table id=\"table2\"[^>]*>"))) << dom.substr(0, 2000);
  Rect table;
  ASSERT_TRUE(ParseRect(m.str(), &table)) << m.str();
  ASSERT_GT(table.w, 400);
  ASSERT_GT(table.h, 100);  // 3 rows, 3 paper rows and the header
  ASSERT_LE(table.y + table.h, kHeight);

  const std::string shot = dir.File("shot.png");
  ASSERT_EQ(std::system((Chromium(dir.File("profile-shot"), "--screenshot=" + shot, url) + " >>" + log + " 2>&1").c_str()),
            0)
      << ReadFileBytes(log);
  testing::RgbaImage image;
  std::string error;
  ASSERT_TRUE(testing::ReadPng(shot, &image, &error)) << error;
  ASSERT_EQ(image.width, kWidth);
  const testing::InkStats s = testing::Ink(image, table.x, table.y, table.w, table.h);
  EXPECT_GT(s.ink_fraction, 0.03);
  // The training boxes' green (#c6efc6) is on screen where the table is: 4 cells in each of 6 rows.
  int green = 0;
  for (int y = table.y; y < table.y + table.h; ++y) {
    for (int x = table.x; x < table.x + table.w; ++x) {
      const uint8_t* p = image.At(x, y);
      green += std::abs(p[0] - 0xc6) < 8 && std::abs(p[1] - 0xef) < 8 && std::abs(p[2] - 0xc6) < 8;
    }
  }
  EXPECT_GT(green, 24 * 100) << "no shaded training boxes visible";
}

}  // namespace
}  // namespace btrl::report
