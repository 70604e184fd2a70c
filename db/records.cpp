#include "db/records.h"

namespace fracmap::db {

std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::pending: return "pending";
    case RunStatus::running: return "running";
    case RunStatus::done: return "done";
    case RunStatus::failed: return "failed";
    case RunStatus::interrupted: return "interrupted";
  }
  return "unknown";
}

std::string_view to_string(OutcomeClass c) {
  switch (c) {
    case OutcomeClass::cross: return "cross";
    case OutcomeClass::dilate: return "dilate";
    case OutcomeClass::arrest: return "arrest";
    case OutcomeClass::not_reached: return "not_reached";
    case OutcomeClass::undecided: return "undecided";
  }
  return "unknown";
}

std::string_view to_string(EventType t) {
  switch (t) {
    case EventType::shear: return "shear";
    case EventType::explosive: return "explosive";
    case EventType::implosive: return "implosive";
  }
  return "unknown";
}

std::optional<RunStatus> parse_run_status(std::string_view s) {
  for (RunStatus r : {RunStatus::pending, RunStatus::running, RunStatus::done, RunStatus::failed,
                      RunStatus::interrupted}) {
    if (to_string(r) == s) return r;
  }
  return std::nullopt;
}

}  // namespace fracmap::db
