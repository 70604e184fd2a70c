add_library(fracmap_db
  band_trace.cpp
  crack_rows.cpp
  export.cpp
  vtk_export.cpp
  json_text.cpp
  merge.cpp
  query.cpp
  reader.cpp
  records.cpp
  run_queries.cpp
  schema.cpp
  snapshot_payload.cpp
  sqlite.cpp
  sqlite_info.cpp
  submissions.cpp
  writer.cpp
)
add_library(fracmap::db ALIAS fracmap_db)
fracmap_export_headers(fracmap_db db)
# db reads engine types only; nothing here includes a studies/ header.
target_link_libraries(fracmap_db PUBLIC fracmap::engine SQLite::SQLite3 fmt::fmt)
fracmap_set_warnings(fracmap_db)
