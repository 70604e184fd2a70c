add_library(fracmap_report
  cairo_info.cpp
  compare.cpp
  criteria.cpp
  data.cpp
  drawing.cpp
  figures.cpp
  plot.cpp
  report.cpp
)
add_library(fracmap::report ALIAS fracmap_report)
fracmap_export_headers(fracmap_report report)
# report/ reads the unit spellings (studies/units.h, figures.cpp) and the
# field records (studies/field_reference.h, report.cpp): its own edge to
# studies, not one borrowed through db (which needs no studies code).
target_link_libraries(fracmap_report PUBLIC fracmap::db fracmap::study fracmap::engine fmt::fmt
  PRIVATE PkgConfig::CAIRO)
fracmap_set_warnings(fracmap_report)
