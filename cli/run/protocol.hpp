// What a worker tells the supervisor: one JSON object a line, {"event": name, ...}.
//   unavailable {reason}         the driver did not start; nothing of it runs
//   driver      {identity}       it started (report::identityToJson)
//   start       {item}           item k begins (a crash or hang from here is item k's)
//   case        {item, record}   a case's record (report::caseToJson)
//   method      {item, record}   a method's record, or {item, skipped: reason}
//   scene       {item, records}  the scene study's frames (report::sceneToJson each)
//   disk-error  {item, error}    a file the worker wrote could not be written: the run stops
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace envmap::cli {

enum class Event { Unavailable, Driver, Start, Case, Method, Scene, DiskError };

inline constexpr std::array<std::string_view, 7> kEventNames = {
    "unavailable", "driver", "start", "case", "method", "scene", "disk-error"};

inline std::string_view eventName(Event e) {
  return kEventNames[size_t(e)];
}
inline std::optional<Event> eventFromName(std::string_view name) {
  for (size_t k = 0; k < kEventNames.size(); ++k)
    if (kEventNames[k] == name) return Event(k);
  return std::nullopt;
}

}  // namespace envmap::cli
