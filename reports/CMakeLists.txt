# rb_reports: turns run folders into the paper's figures and tables (issue 8, part 5). Reads
# files only -- no physics, algorithms or suite; scenes through rb_scene, the scene reader
# alone -- so a report can be rebuilt anywhere the run folders are copied to.
# Figures are drawn by the `gnuplot` executable at run time.
add_library(rb_reports
  csv.cpp
  runs.cpp
  csv_rows.cpp
  scene_outline.cpp
  utc_time.cpp
  learning_curves.cpp
  heatmaps.cpp
  bootstrap.cpp
  tables.cpp
  gnuplot.cpp
  html.cpp
  figure_style.cpp
  panel_grid.cpp
  figures.cpp
  curve_figures.cpp
  value_line_figure.cpp
  report.cpp
  report_tables.cpp
  variants_table.cpp
)
target_include_directories(rb_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_reports PUBLIC rb_scene rb_common nlohmann_json::nlohmann_json)
