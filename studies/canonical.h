#pragma once
// Canonical form and identity of a resolved scene.
//
// canonical_json: compact JSON of every identity field of engine::Scene,
// nested as the engine struct (material, specimen, sigma_H, prefractures
// [...], ...), SI values, keys sorted, doubles in shortest round-trip form
// (so 30, 30.0 and "30 deg" vs theta_deg = 30 give the same text), plus the
// fidelity name. Scene::name and numerics.threads are left out: they never
// change results, so runs stay shared between studies. A field with a
// `present` predicate (the grading keys, confinement.absorbing_walls,
// prefracture.tensile_factor) is in it only when that holds, so the runs
// stored before it keep their ids.
// This is the JSON the database stores as the resolved scene.
//
// run_id: 16 hex digits of FNV-1a 64 over the model version, a newline and
// the canonical JSON.
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/scene.h"

namespace fracmap::study {

std::string canonical_json(const engine::Scene& scene, std::string_view fidelity);
std::string run_id(std::string_view canonical_json);

// FRACMAP_MODEL_VERSION: bumped when the physics changes.
std::string_view model_version();

std::uint64_t fnv1a64(std::string_view bytes);
// Shortest text that parses back to the same double; -0 prints as 0.
std::string format_double(double v);
// A JSON string literal with the quotes.
std::string json_quote(std::string_view s);

}  // namespace fracmap::study
