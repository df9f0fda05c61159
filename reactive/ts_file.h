// ts.json: T' on disk (layout in docs/ts-format.md). Written atomically; read back with an
// error naming the key when anything does not fit. Per-state data are flat int arrays so
// that loading stays a small part of a repair.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "reactive/transition_system.h"

namespace mars::reactive {

inline constexpr int kTsFormatVersion = 1;

nlohmann::json ts_to_json(const TransitionSystem& ts);
void write_ts_file(const std::string& path, const TransitionSystem& ts);

// Throws mars::InputError naming `file` and the key.
TransitionSystem ts_from_json(const nlohmann::json& json, const std::string& file);
TransitionSystem read_ts_file(const std::string& path);

}  // namespace mars::reactive
