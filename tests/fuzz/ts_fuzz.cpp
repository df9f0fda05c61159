// libFuzzer target for the T' readers (reactive/ts_file.h): the ts.json text reader
// (read_ts_json_text) and the file path `mars repair` takes (read_ts_file: the binary T' when
// the bytes start with its magic, else ts.json), fed the same bytes. Only mars::Error may
// come out.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "reactive/tprime/ts_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mars::reactive::read_ts_json_text(text, "ts.json");
  } catch (const mars::Error&) {
  }
  static const std::string path = "/tmp/mars-ts-fuzz-" + std::to_string(getpid()) + ".json";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    try {
      mars::reactive::read_ts_file(path);
    } catch (const mars::Error&) {
    }
  }
  return 0;
}
