// libFuzzer target for the output.sas reader: any text is read or refused with a
// mars::Error; a task that is read must pass sas::validate and write back to text that reads
// to the same text again (the reader's promise in sas/output_sas.h).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "sas/output_sas.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mars::sas::Task task;
  try {
    task = mars::sas::read_output_sas(text, "input.sas");
  } catch (const mars::Error&) {
    return 0;
  }
  mars::sas::validate(task);  // throws InternalError (a bug) when the reader let it pass
  const std::string written = mars::sas::write_output_sas(task);
  if (mars::sas::write_output_sas(mars::sas::read_output_sas(written, "again.sas")) != written)
    std::abort();
  return 0;
}
