#pragma once
// Units: the physical category of each scene field and the spellings a
// scene or study file may use for it (as a string "13 MPa" or a key
// suffix sigma_H_MPa), each with its exact conversion to SI.
#include <span>
#include <string>
#include <string_view>

namespace fracmap::study {

// Physical unit category; every value is stored in its SI unit.
enum class UnitKind {
  none,          // dimensionless or not a number
  length,        // m
  stress,        // Pa (also moduli)
  angle,         // rad
  viscosity,     // Pa*s
  permeability,  // m^2
  flow_rate,     // m^3/s per metre of thickness
  time,          // s
  density,       // kg/m^3
  force,         // N
  velocity,      // m/s
};

// A unit spelling and its conversion to SI: si = value * scale, or
// value / scale when divide (so that 40 mm is exactly the double 0.04).
struct UnitSpelling {
  std::string_view text;    // as written in a string value: "MPa", "Pa*s", "m^2"
  std::string_view suffix;  // as written after a key: "MPa", "Pa_s", "m2"
  UnitKind kind;
  double scale;
  bool divide;
  double to_si(double v) const { return divide ? v / scale : v * scale; }
};
std::span<const UnitSpelling> unit_spellings();
const UnitSpelling* find_unit_text(UnitKind kind, std::string_view text);
const UnitSpelling* find_unit_suffix(UnitKind kind, std::string_view suffix);
std::string_view si_unit_name(UnitKind kind);  // "Pa", "m", "-" for none
std::string_view unit_kind_name(UnitKind kind);  // "stress", "length", ...
std::string valid_unit_texts(UnitKind kind);     // "Pa, kPa, MPa, GPa"
std::string valid_unit_suffixes(UnitKind kind);  // "_Pa, _kPa, _MPa, _GPa"

}  // namespace fracmap::study
