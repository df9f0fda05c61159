// The container of the binary T' (reactive/tprime/ts_binary.h): a 64-byte header (magic, version,
// byte order, file size, the section table's checksum), a table of named sections, and the
// sections, each at an offset that is a multiple of 8. A section is checked whole (one
// checksum over its bytes) or by blocks (a checksum per block of records, kept beside it,
// and one over those checksums), so that a reader checks a large array one block at a time,
// when it first reads from that block. Nothing here knows what T' puts in the sections.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/mapped_file.h"
#include "reactive/tprime/column.h"

namespace mars::reactive {

inline constexpr std::array<char, 8> kTsMagic = {'M', 'A', 'R', 'S', '-', 'T', 'S', '\x1a'};

// Four independent lanes over 32-byte blocks (so the multiplies overlap), folded by the one
// hash of the code base.
std::uint64_t section_checksum(const std::byte* data, std::size_t size);

class SectionWriter {
 public:
  SectionWriter();
  ~SectionWriter();
  // A section checked whole when read.
  void add(const char* name, const void* data, std::size_t element_bytes, std::size_t count);
  // A section checked by blocks of records of `record_elements` elements (a packed state),
  // `block_records` records a block (rounded down to a power of two; 0: about a page).
  void add_blocks(const char* name, const void* data, std::size_t element_bytes, std::size_t count,
                  std::size_t record_elements = 1, std::size_t block_records = 0);
  template <typename T>
  void add(const char* name, std::span<const T> values) {
    add(name, values.data(), sizeof(T), values.size());
  }
  template <typename T>
  void add(const char* name, const std::vector<T>& values) {
    add(name, std::span<const T>(values));
  }
  // The file: header, table, sections. `words_per_state`, `states`, `transitions` go into
  // the header for tools that read only it.
  std::string finish(std::uint32_t version, std::uint32_t words_per_state, std::uint64_t states,
                     std::uint64_t transitions);

 private:
  struct Part;
  std::vector<Part> parts_;
};

// What the header says, once checked.
struct SectionFileHeader {
  std::uint32_t version = 0;
  std::uint32_t words_per_state = 0;
  std::uint64_t num_states = 0;
  std::uint64_t num_transitions = 0;
};

class SectionReader {
 public:
  static constexpr std::uint64_t kAnyCount = ~std::uint64_t{0};

  // Maps `path` and checks the header (magic, byte order, `version`, its checksum, the file
  // size) and the section table. Throws InputError naming the file.
  SectionReader(const std::string& path, std::uint32_t version);
  ~SectionReader();

  const SectionFileHeader& header() const { return header_; }
  // Where each section lies (for tools and tests that damage one on purpose).
  struct Place {
    std::string name;
    std::uint64_t offset = 0;
    std::uint64_t bytes = 0;
    bool by_blocks = false;
  };
  std::vector<Place> places() const;
  const std::string& path() const;
  [[noreturn]] void fail(const std::string& what) const;

  // A section checked whole now: its element size, count (unless kAnyCount) and checksum.
  template <typename T>
  std::span<const T> whole(const char* name, std::uint64_t count) const {
    return as<T>(checked_whole(name, sizeof(T), count));
  }
  // The same, checked only when `check()` of the result is called (a part a query may never
  // use): the bytes, and the check.
  template <typename T>
  std::span<const T> unchecked(const char* name, std::uint64_t count) const {
    return as<T>(place(name, sizeof(T), count, 0));
  }
  void check_whole(const char* name) const;

  // A section checked by blocks: `records` records of `record_elements` elements. Each block
  // is checked when first touched (BlockCheck in column.h): the block's checksum, then
  // `values(all, first, end)` on its records [first, end) of the section's elements `all`,
  // which throws InputError when one does not fit. The BlockCheck lives as long as this
  // reader.
  template <typename T, typename Values>
  std::pair<std::span<const T>, const BlockCheck*> blocks(const char* name, std::uint64_t records,
                                                          std::uint64_t record_elements,
                                                          Values values) {
    const Placed p = place(name, sizeof(T), records * record_elements, record_elements);
    const std::span<const T> all = as<T>(p);
    const BlockCheck* check = make_block_check(
        p, [all, values](std::size_t first, std::size_t end) mutable { values(all, first, end); });
    return {all, check};
  }

 private:
  struct Placed {
    std::size_t section;
    const std::byte* data;
    std::uint64_t count;
  };
  template <typename T>
  static std::span<const T> as(const Placed& p) {
    return {reinterpret_cast<const T*>(p.data), static_cast<std::size_t>(p.count)};
  }
  // `record_elements` 0: any records (a section only counted or checked whole).
  Placed place(const char* name, std::size_t element_bytes, std::uint64_t count,
               std::uint64_t record_elements = 1) const;
  Placed checked_whole(const char* name, std::size_t element_bytes, std::uint64_t count) const;
  const BlockCheck* make_block_check(const Placed& p,
                                     std::function<void(std::size_t, std::size_t)> values);

  struct State;
  std::unique_ptr<State> state_;
  SectionFileHeader header_;
};

}  // namespace mars::reactive
