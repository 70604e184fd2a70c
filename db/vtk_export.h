#pragma once
// `fracmap export --vtk DIR --run ID`: one run for ParaView as VTK XML
// PolyData (.vtp, ASCII) and a collection (.pvd) that gives each snapshot its
// time, so ParaView animates in seconds (ParaView's PVD reader opens only the
// XML formats, not legacy .vtk). Files, NNNN numbering the run's state
// snapshots in time order:
//   run.pvd             the collection (when the run stored state snapshots): at
//                       each snapshot's time (s since injection start, injected
//                       time: docs/decisions/0009) the parts particles (0),
//                       bonds (1, when stored), fluid (2) and cracks (3) of it
//   particles_NNNN.vtp  particles as vertices: radius, velocity, pressure, in_band
//   bonds_NNNN.vtp      intact bonds as lines (only when the snapshot stores them)
//   fluid_NNNN.vtp      fluid domains (pressure, domain_area) when the snapshot
//                       stores them, else the pressurised particles (pressure,
//                       particle_area)
//   cracks_NNNN.vtp     the cracks recorded up to the snapshot's time as segments
//   cracks.vtp          every crack of the run (after the last snapshot too),
//                       not in the collection
// Crack cell data: type_shear (1 shear, 0 tensile), time (the stored clock),
// injection_time (s since injection start; negative: during confinement;
// only when the run stores its injection start), energy, size, in_band.
#include <string>
#include <vector>

namespace fracmap::db {

// Throws NotFound / SchemaError for the database, ExportError (db/export.h)
// when the run is unknown or has nothing stored, Error for I/O.
std::vector<std::string> export_vtk(const std::string& db_path, const std::string& run_id,
                                    const std::string& dir);

}  // namespace fracmap::db
