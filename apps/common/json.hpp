#pragma once
/// \file json.hpp
/// Json: the type of every summary.json, nlohmann::ordered_json (keys keep their insertion order,
/// so the same run writes the same bytes; integers stay exact integers, seeds included).
///
/// Caution: an ordered_json object keeps its members in a vector, so a reference to a member
/// (`Json& r = s["results"]`) is invalidated when a key is added to the same object `s`. Fill a
/// member through its reference only while its parent gets no new keys.

#include <nlohmann/json.hpp>

#include <string>

namespace springs::app {

using Json = nlohmann::ordered_json;

/// Two-space indented text with a final newline. NaN and infinities become null (JSON has
/// neither). Text that is not valid UTF-8 is written with U+FFFD in place of each invalid byte,
/// never raw; option values are checked for UTF-8 at parse time (Parameters), so only text from
/// elsewhere (a system error message) can reach this.
inline std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace springs::app
