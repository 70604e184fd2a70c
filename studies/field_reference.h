#pragma once
// The recorded figures of a field stimulation that a field scene is
// compared with (issue 21): studies/records/*.toml, compiled into the
// binary (studies/CMakeLists.txt) so that `fracmap report` keeps drawing from
// the database and this binary alone. The format: [source] reference, note,
// scene (the preset the record is compared with); [record] events_located,
// events_upper_layer, events_lower_layer, mw_min, mw_max,
// treating_pressure_max_MPa, injection_hours, fault_leakage (a string,
// optional).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fracmap::study {

struct FieldReference {
  std::string file;        // where it came from, e.g. studies/records/bonner.toml
  std::string scene;       // preset it is compared with, e.g. bonner-field
  std::string reference;   // the source, as the file names it
  std::string note;        // empty: none
  std::int64_t events_located = 0, events_upper_layer = 0, events_lower_layer = 0;
  double mw_min = 0.0, mw_max = 0.0;
  double treating_pressure_max_Pa = 0.0;  // "below" this
  double injection_s = 0.0;
  std::string fault_leakage;  // what the record says of the leakage through the fault; empty: nothing
};

// Parses one record file; throws InputError naming each bad or missing key.
FieldReference parse_field_reference(std::string_view text, std::string_view file);

// The records compiled in, parsed once (a bad file is a build-time mistake:
// the first call throws InputError).
const std::vector<FieldReference>& field_references();
// The record compared with `preset`; nullptr without one.
const FieldReference* find_field_reference(std::string_view preset);

// The preset a study or scene file's text starts from: [study] scene when it
// names a preset, or the top-level `preset` of a scene file; empty when
// neither (a scene file path, a bare scene, or text that does not parse).
std::string scene_preset_of(std::string_view text);
// Whether a study text's [study] scene names a scene file rather than a
// preset (the file's text is then stored apart, schema 8).
bool names_scene_file(std::string_view text);

// A preset of the field family (its calibrated material is "field").
bool is_field_preset(std::string_view preset);

}  // namespace fracmap::study
