#pragma once
// `fracmap report`: rebuilds, from the database alone, one self-contained
// index.html (figures as inline SVG, PNG copies under figures/) for a study
// or for every study in the database.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/criteria.h"

namespace fracmap::report {

struct ReportOptions {
  std::string db_path = "fracmap.db";
  std::optional<std::string> study;  // all studies when unset
  std::string out_dir;               // empty: default_out_dir(db_path, study)
  CriteriaOptions criteria;
  double png_scale = 2.0;            // PNG pixels per SVG unit
};

struct ReportSummary {
  std::string index_html;
  std::vector<std::string> studies;
  std::size_t map_symbols = 0;       // symbols on all map panels
  std::size_t figures = 0;           // figures written (each as SVG and PNG)
};

// <directory of the database>/<db file stem>-report[/<study>].
std::string default_out_dir(const std::string& db_path, const std::optional<std::string>& study);

// Throws db::NotFound / db::SchemaError for the database, ReportError for
// a study that is not there, std::runtime_error for I/O.
ReportSummary build_report(const ReportOptions& options);

struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace fracmap::report
