// The binary T' (`mars extend -o ts.mars`): the arrays of T' as they are used in memory
// (the packed states and their hash table, the per-state fields, the transitions in
// compressed rows) behind a header with the format, the version, the sizes and checksums,
// so that `mars repair` maps the file and reads it in place. Layout in docs/ts-format.md.
// A truncated, damaged or foreign file is bad input (exit 31), never a crash.
#pragma once

#include <string>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

inline constexpr int kTsBinaryVersion = 2;  // 2: a failure model's seed fields

// The whole file's bytes.
std::string ts_to_binary(const TransitionSystem& ts);

// True when the file starts with the binary T''s magic bytes.
bool is_ts_binary_file(const std::string& path);

// Maps `path` and checks it: the header, every section's place, size and checksum, and
// every value's range (so that no later index can leave an array). Throws InputError
// naming the file and the section.
TransitionSystem read_ts_binary(const std::string& path);

}  // namespace mars::reactive
