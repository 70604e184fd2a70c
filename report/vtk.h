#pragma once
// `fracmap export --vtk DIR --run ID`: legacy ASCII VTK (POLYDATA) files for
// ParaView, from a run's stored state snapshots and cracks:
//   particles_NNNN.vtk  points with radius, velocity, pressure, in_band
//   bonds_NNNN.vtk      intact bonds as lines (when the snapshot has them)
//   fluid_NNNN.vtk      fluid domains (pressure, area) when the snapshot has
//                       them, else the pressurised particles' pressure
//   cracks.vtk          every crack as a segment: type, time, energy, in_band
// NNNN numbers the snapshots in time order, so ParaView reads each set as a
// time series.
#include <string>
#include <vector>

namespace fracmap::report {

// Throws db::NotFound / db::SchemaError for the database, ReportError when
// the run is unknown or has nothing stored, std::runtime_error for I/O.
std::vector<std::string> export_vtk(const std::string& db_path, const std::string& run_id,
                                    const std::string& dir);

}  // namespace fracmap::report
