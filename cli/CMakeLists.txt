add_executable(fracmap
  main.cpp
  cmd_version.cpp
  cmd_query.cpp
  cmd_status.cpp
  cmd_export.cpp
  cmd_report.cpp
  cmd_classify.cpp
  cmd_compare.cpp
  cmd_validate.cpp
  cmd_expand.cpp
  cmd_run.cpp
  cmd_merge.cpp
  cmd_slurm.cpp
  cmd_labtest.cpp
  cmd_scene.cpp
)
target_link_libraries(fracmap PRIVATE fracmap::runner fracmap::study fracmap::db fracmap::report fracmap::engine
  CLI11::CLI11 fmt::fmt TBB::tbb)
fracmap_export_headers(fracmap cli PRIVATE)
fracmap_set_warnings(fracmap)
