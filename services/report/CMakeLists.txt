# btrl_report: `btrl report` — Table 1 (or, for pivoting sweeps, Table 2), the learning-curve
# figures (gnuplot) and index.html of one sweep or several, from a results database. Reads storage,
# parses configs and takes the pivoting box set from btrl_tasks; never links LibTorch, Bullet or
# DDS, so a report runs on a machine (or a CLI build) without them.
add_library(btrl_report
  convergence.cc
  convergence_table.cc
  gnuplot_figure.cc
  index_html.cc
  learning_curves.cc
  report.cc
  subprocess.cc
  sweep_data.cc
  table1.cc
  table2.cc
  text_file.cc)
target_link_libraries(btrl_report PUBLIC btrl_storage btrl_config btrl_common PRIVATE btrl_tasks)

if(BTRL_BUILD_TESTS)
  find_package(PNG REQUIRED)
  add_library(btrl_report_testing testing/report_fixture.cc testing/png_image.cc)
  target_link_libraries(btrl_report_testing PUBLIC btrl_report btrl_storage_testing PNG::PNG GTest::gtest
                        PRIVATE btrl_tasks)
endif()
btrl_test(NAME report_test
  SOURCES convergence_test.cc gnuplot_figure_test.cc table1_test.cc table2_test.cc report_test.cc
  LIBS btrl_report_testing tinyxml2::tinyxml2)
# Renders index.html in headless Chromium (skips, saying so, when chromium is not installed).
btrl_test(NAME report_browser_test SOURCES report_browser_test.cc LIBS btrl_report_testing
  TIMEOUT 180)
