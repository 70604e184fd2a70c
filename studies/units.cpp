#include "studies/units.h"

#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

namespace fracmap::study {

namespace {

using U = UnitKind;

constexpr double kMilliDarcy = 9.869233e-16;  // m^2

const std::array<UnitSpelling, 43> kUnits{{
    {"m", "m", U::length, 1, false},
    {"cm", "cm", U::length, 100, true},
    {"mm", "mm", U::length, 1000, true},
    {"um", "um", U::length, 1e6, true},
    {"km", "km", U::length, 1000, false},
    {"Pa", "Pa", U::stress, 1, false},
    {"kPa", "kPa", U::stress, 1e3, false},
    {"MPa", "MPa", U::stress, 1e6, false},
    {"GPa", "GPa", U::stress, 1e9, false},
    {"rad", "rad", U::angle, 1, false},
    {"deg", "deg", U::angle, std::numbers::pi / 180.0, false},
    {"Pa*s", "Pa_s", U::viscosity, 1, false},
    {"Pa.s", "Pa_s", U::viscosity, 1, false},
    {"Pa s", "Pa_s", U::viscosity, 1, false},
    {"mPa*s", "mPa_s", U::viscosity, 1000, true},
    {"mPa.s", "mPa_s", U::viscosity, 1000, true},
    {"mPa s", "mPa_s", U::viscosity, 1000, true},
    {"cP", "cP", U::viscosity, 1000, true},
    {"m^2", "m2", U::permeability, 1, false},
    {"m2", "m2", U::permeability, 1, false},
    {"md", "md", U::permeability, kMilliDarcy, false},
    {"mD", "mD", U::permeability, kMilliDarcy, false},
    {"D", "D", U::permeability, kMilliDarcy * 1e3, false},
    {"uD", "uD", U::permeability, kMilliDarcy * 1e-3, false},
    {"nD", "nD", U::permeability, kMilliDarcy * 1e-6, false},
    {"m^3/s", "m3_s", U::flow_rate, 1, false},
    {"m3/s", "m3_s", U::flow_rate, 1, false},
    {"L/s", "L_s", U::flow_rate, 1000, true},
    {"mL/s", "mL_s", U::flow_rate, 1e6, true},
    {"m^3/min", "m3_min", U::flow_rate, 60, true},
    {"s", "s", U::time, 1, false},
    {"ms", "ms", U::time, 1000, true},
    {"min", "min", U::time, 60, false},
    {"h", "h", U::time, 3600, false},
    {"kg/m^3", "kg_m3", U::density, 1, false},
    {"kg/m3", "kg_m3", U::density, 1, false},
    {"g/cm^3", "g_cm3", U::density, 1000, false},
    {"g/cm3", "g_cm3", U::density, 1000, false},
    {"N", "N", U::force, 1, false},
    {"kN", "kN", U::force, 1e3, false},
    {"MN", "MN", U::force, 1e6, false},
    {"m/s", "m_s", U::velocity, 1, false},
    {"km/s", "km_s", U::velocity, 1000, false},
}};

}  // namespace

std::span<const UnitSpelling> unit_spellings() { return kUnits; }

const UnitSpelling* find_unit_text(UnitKind kind, std::string_view text) {
  for (const auto& u : kUnits) {
    if (u.kind == kind && u.text == text) return &u;
  }
  return nullptr;
}

const UnitSpelling* find_unit_suffix(UnitKind kind, std::string_view suffix) {
  for (const auto& u : kUnits) {
    if (u.kind == kind && u.suffix == suffix) return &u;
  }
  return nullptr;
}

std::string_view si_unit_name(UnitKind kind) {
  switch (kind) {
    case UnitKind::none: return "-";
    case UnitKind::length: return "m";
    case UnitKind::stress: return "Pa";
    case UnitKind::angle: return "rad";
    case UnitKind::viscosity: return "Pa*s";
    case UnitKind::permeability: return "m^2";
    case UnitKind::flow_rate: return "m^3/s";
    case UnitKind::time: return "s";
    case UnitKind::density: return "kg/m^3";
    case UnitKind::force: return "N";
    case UnitKind::velocity: return "m/s";
  }
  return "?";
}

std::string_view unit_kind_name(UnitKind kind) {
  switch (kind) {
    case UnitKind::none: return "dimensionless";
    case UnitKind::length: return "length";
    case UnitKind::stress: return "stress";
    case UnitKind::angle: return "angle";
    case UnitKind::viscosity: return "viscosity";
    case UnitKind::permeability: return "permeability";
    case UnitKind::flow_rate: return "flow rate";
    case UnitKind::time: return "time";
    case UnitKind::density: return "density";
    case UnitKind::force: return "force";
    case UnitKind::velocity: return "velocity";
  }
  return "?";
}

std::string valid_unit_texts(UnitKind kind) {
  std::string s;
  for (const auto& u : kUnits) {
    if (u.kind != kind) continue;
    if (!s.empty()) s += ", ";
    s += u.text;
  }
  return s;
}

std::string valid_unit_suffixes(UnitKind kind) {
  std::vector<std::string_view> seen;
  std::string s;
  for (const auto& u : kUnits) {
    if (u.kind != kind || std::find(seen.begin(), seen.end(), u.suffix) != seen.end()) continue;
    seen.push_back(u.suffix);
    if (!s.empty()) s += ", ";
    s += "_";
    s += u.suffix;
  }
  return s;
}

}  // namespace fracmap::study
