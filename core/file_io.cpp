#include "core/file_io.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/output_set.h"

namespace mars {

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError::in_file(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(path, fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError::in_file(path, "read error");
  return std::move(buffer).str();
}

void write_file_atomically(const std::string& path, const std::string& content) {
  OutputSet output;
  output.add(path);
  output.stage(path, content);
  output.commit();
}

}  // namespace mars
