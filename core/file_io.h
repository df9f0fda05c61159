// Reading input files and writing output files atomically: a file mars writes is either
// complete or absent, never half-written (temporary file in the same folder, then rename).
#pragma once

#include <string>

namespace mars {

// Whole file as bytes. Throws InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);

// Writes `content` to `path` atomically; "-" writes to stdout. Throws mars::Error. A command
// with outputs decides them before its work with an OutputSet (core/output_set.h) instead.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace mars
