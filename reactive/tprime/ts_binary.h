// The binary T' (`mars extend -o ts.mars`): everything a query needs, in the form the query
// uses it: the task (variables, values, operators) as flat arrays with its names in one
// string table, the plan, kernels and suffix costs, the agent's operators, the tables the
// observation reader looks atoms up in, the successor generator, and the arrays of T' itself
// (the packed states and their hash table, the per-state fields, the transitions in
// compressed rows), behind a header with the format, the version, the sizes and checksums.
// `mars repair` maps the file and reads it in place: nothing is parsed or built, and the
// large arrays are checked block by block on first use, so what a query does not touch is
// never read. Layout in docs/ts-format.md. A truncated, damaged, foreign or older file is
// bad input (exit 31) with the file and what is wrong, never a crash.
#pragma once

#include <string>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

// 2: arrays and a string table; 3: failure-model seeds; 4: the task read in place, indexes.
inline constexpr int kTsBinaryVersion = 4;

// The whole file's bytes.
std::string ts_to_binary(const TransitionSystem& ts);

// True when the file starts with the binary T''s magic bytes.
bool is_ts_binary_file(const std::string& path);

// Maps `path` and checks the header, the section table and everything read now (the task,
// the plan, the kernels, the atom tables: their checksums and every index they hold). The
// packed states, their hash table, the per-state fields and the transitions are checked a
// block at a time when first read, the successor generator when first asked for. Throws
// InputError naming the file and the section, now or at that first read.
TransitionSystem read_ts_binary(const std::string& path);

}  // namespace mars::reactive
