// libFuzzer target for the T' readers (reactive/tprime/ts_file.h): the ts.json text reader
// (read_ts_json_text) and the file path `mars repair` takes (read_ts_file: the binary T' when
// the bytes start with its magic, else ts.json), fed the same bytes. A binary T' checks its
// large arrays block by block when a query first reads them, and its successor generator
// when first asked for, so a T' that loads is also queried: every state looked up and
// repaired, every block and the successor generator checked. Only mars::Error may come out.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/ts_file.h"

namespace {

// What queries read of a T' that loaded, bounded so that one input stays fast.
void query(const mars::reactive::TransitionSystem& ts) {
  using namespace mars::reactive;
  const RepairContext ctx(ts);
  const int count = std::min(ts.num_states(), 64);
  for (int id = 0; id < count; ++id) {
    RepairQuery q;
    q.observation = observation_of_state(ts.state(id));
    q.online_budget = 50;
    q.find_help = false;
    repair(ctx, q);
  }
  ts.check_all();
  ctx.successors();
}

}  // namespace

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
      query(mars::reactive::read_ts_file(path));
    } catch (const mars::Error&) {
    }
  }
  return 0;
}
