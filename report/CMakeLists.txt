add_library(fracmap_report
  cairo_info.cpp
  compare.cpp
  criteria.cpp
  data.cpp
  drawing.cpp
  figures.cpp
  plot.cpp
  report.cpp
  vtk.cpp
)
add_library(fracmap::report ALIAS fracmap_report)
target_include_directories(fracmap_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracmap_report PUBLIC fracmap::db fracmap::engine fmt::fmt PRIVATE PkgConfig::CAIRO)
fracmap_set_warnings(fracmap_report)
