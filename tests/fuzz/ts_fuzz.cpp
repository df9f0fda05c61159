// libFuzzer target for the ts.json readers (reactive/ts_file.h): the DOM path (ts_from_json)
// and the file path `mars repair` takes (read_ts_file, its own scanner), fed the same bytes.
// Only mars::Error may come out.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/json_file.h"
#include "reactive/ts_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mars::reactive::ts_from_json(mars::parse_json_text(text, "ts.json"), "ts.json");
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
