#pragma once
// `fracmap compare STUDY_A STUDY_B`: which cells changed class between two
// studies (or one study at two fidelities). Cells are matched by theta, the
// stresses, alpha, beta, the pre-fracture and every study axis other than a
// seed (the fidelity is not a coordinate, so NAME and NAME@FIDELITY match);
// each side's class is its cell's majority over its seeds (interaction_cells).
#include <cstddef>
#include <string>
#include <vector>

#include "report/data.h"
#include "report/drawing.h"

namespace fracmap::report {

struct CellSide {
  std::string cls;        // majority, "tie", or empty when no run has a class yet
  double agreement = 0.0; // the majority's share of the classified runs
  std::int64_t runs = 0, classified = 0;
};

struct CellChange {
  double theta_deg = 0.0, sigma_H_MPa = 0.0, sigma_h_MPa = 0.0, dsigma_MPa = 0.0;
  double alpha = 0.0, beta = 0.0;
  std::int64_t prefracture = 0;
  std::string axes;     // the other axes, "viscosity = 10 mPa·s, ..."
  CellSide a, b;
  bool changed() const { return !a.cls.empty() && !b.cls.empty() && a.cls != b.cls; }
};

struct Comparison {
  std::string a, b;                // study names
  std::vector<CellChange> cells;   // in both, in A's cell order
  std::size_t only_a = 0, only_b = 0;
  std::size_t changed() const;
  std::size_t compared() const;    // cells with a class on both sides
};

// Throws ReportError when a study is not in the database.
Comparison compare_studies(ReportData& data, const std::string& a, const std::string& b);

// dsigma against theta: each matched cell a disc, left half A's class, right
// half B's, ringed where the class changed (SVG groups "diff-cell" with
// data-a, data-b, data-changed).
Drawing difference_figure(const Comparison& c);

}  // namespace fracmap::report
