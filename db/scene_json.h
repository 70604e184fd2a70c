#pragma once
// Where the database looks inside a run's resolved scene JSON (runs.scene_json).
// The studies module writes that JSON in canonical form mirroring the field
// names of engine::Scene, SI units, e.g.
//
//   {"fidelity":"fast",
//    "prefractures":[{"theta":1.047,"strength_ratio":0.5,"aperture_ratio":2.0,...}],
//    "sigma_H":1.0e7, "sigma_h":5.0e6,
//    "specimen":{"seed":1,...}, ...}
//
// theta is in rad and stresses in Pa. Only these paths are read (by the
// interaction_map view); everything else in the JSON is opaque to the db.
// The view is created by a migration from these constants: changing one
// needs a new migration that recreates the view.
namespace fracmap::db::scene_json {

inline constexpr const char* kSigmaH = "$.sigma_H";           // Pa
inline constexpr const char* kSigmaLowerH = "$.sigma_h";      // Pa
inline constexpr const char* kSeed = "$.specimen.seed";       // integer
inline constexpr const char* kFidelity = "$.fidelity";        // preset name
// Array of pre-fractures; the view indexes it with outcomes.prefracture.
inline constexpr const char* kPrefractures = "$.prefractures";
inline constexpr const char* kTheta = "theta";                // rad, per pre-fracture
inline constexpr const char* kAlpha = "strength_ratio";       // -, per pre-fracture
inline constexpr const char* kBeta = "aperture_ratio";        // -, per pre-fracture

}  // namespace fracmap::db::scene_json
