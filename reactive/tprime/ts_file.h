// T' on disk, in two forms with the same content (layouts in docs/ts-format.md): ts.json for
// people and scripts, and the binary T' that `mars repair` maps into memory
// (reactive/tprime/ts_binary.h). Written atomically; read back with an error naming the key or
// section (exit 31) when anything does not fit.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

inline constexpr int kTsFormatVersion = 4;  // 3: a failure model's seed fields; 4: seed_search

nlohmann::json ts_to_json(const TransitionSystem& ts);
void write_ts_file(const std::string& path, const TransitionSystem& ts);

// ts.json text; throws InputError naming `path` and the key (with line and column where the
// key is in the text).
TransitionSystem read_ts_json_text(const std::string& text, const std::string& path);
// Either form, told apart by the binary T''s magic bytes.
TransitionSystem read_ts_file(const std::string& path);

}  // namespace mars::reactive
