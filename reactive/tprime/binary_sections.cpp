#include "reactive/tprime/binary_sections.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cstring>

#include "core/error.h"
#include "core/hash.h"

namespace mars::reactive {
namespace {

constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kNameBytes = 16;
constexpr std::uint32_t kWhole = 0xffffffff;  // block_shift of a section checked whole
constexpr std::size_t kBlockBytes = 1024;     // what a first read checks: a quarter page

struct Header {
  std::array<char, 8> magic;
  std::uint32_t version;
  std::uint32_t byte_order;
  std::uint64_t file_bytes;
  std::uint32_t num_sections;
  std::uint32_t words_per_state;
  std::uint64_t num_states;
  std::uint64_t num_transitions;
  std::uint64_t table_checksum;   // of the section table
  std::uint64_t header_checksum;  // of the 56 bytes before it
};
static_assert(sizeof(Header) == kHeaderBytes);

struct Section {
  char name[kNameBytes];
  std::uint32_t element_bytes;
  std::uint32_t record_elements;  // elements per record (a packed state: its words)
  std::uint64_t offset;
  std::uint64_t count;        // elements
  std::uint64_t checksum;     // of the bytes; by blocks: of the block checksums
  std::uint32_t block_shift;  // blocks of 2^shift records; kWhole: checked whole
  std::uint32_t reserved;
  std::uint64_t sums_offset;  // by blocks: one u64 checksum per block
};
constexpr std::size_t kSectionBytes = sizeof(Section);
static_assert(kSectionBytes == 64);

std::size_t aligned(std::size_t n) { return (n + 7) & ~std::size_t{7}; }

// Records per block: a power of two, about a page of them.
std::uint32_t block_shift_for(std::size_t record_bytes) {
  std::uint32_t shift = 0;
  while ((record_bytes << (shift + 1)) <= kBlockBytes) ++shift;
  return shift;
}

std::uint64_t block_count(std::uint64_t records, std::uint32_t shift) {
  return records == 0 ? 0 : ((records - 1) >> shift) + 1;
}

}  // namespace

std::uint64_t section_checksum(const std::byte* data, std::size_t size) {
  std::uint64_t lane[4] = {0x9e3779b97f4a7c15ULL, 0xbf58476d1ce4e5b9ULL, 0x94d049bb133111ebULL,
                           size};
  std::size_t i = 0;
  for (; i + 32 <= size; i += 32) {
    for (int k = 0; k < 4; ++k) {
      std::uint64_t word;
      std::memcpy(&word, data + i + 8 * k, 8);
      lane[k] = (lane[k] ^ word) * 0xff51afd7ed558ccdULL;
      lane[k] ^= lane[k] >> 32;
    }
  }
  Hasher h(size);
  for (std::uint64_t l : lane) h.add(l);
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, data + i, 8);
    h.add(word);
  }
  std::uint64_t tail = 0;
  if (size > i) std::memcpy(&tail, data + i, size - i);
  h.add(tail);
  return h.finish();
}

struct SectionWriter::Part {
  Section section;
  std::string bytes;
  std::vector<std::uint64_t> sums;  // by blocks
};

SectionWriter::SectionWriter() = default;
SectionWriter::~SectionWriter() = default;

void SectionWriter::add(const char* name, const void* data, std::size_t element_bytes,
                        std::size_t count) {
  Part part{};
  if (std::strlen(name) >= kNameBytes)
    throw InternalError(
        fmt::format("section name '{}' longer than {} bytes", name, kNameBytes - 1));
  std::strncpy(part.section.name, name, kNameBytes - 1);
  part.section.element_bytes = static_cast<std::uint32_t>(element_bytes);
  part.section.record_elements = 1;
  part.section.count = count;
  part.section.block_shift = kWhole;
  if (count > 0) part.bytes.assign(static_cast<const char*>(data), element_bytes * count);
  part.section.checksum =
      section_checksum(reinterpret_cast<const std::byte*>(part.bytes.data()), part.bytes.size());
  parts_.push_back(std::move(part));
}

void SectionWriter::add_blocks(const char* name, const void* data, std::size_t element_bytes,
                               std::size_t count, std::size_t record_elements,
                               std::size_t block_records) {
  add(name, data, element_bytes, count);
  Part& part = parts_.back();
  const std::size_t record_bytes = element_bytes * std::max<std::size_t>(1, record_elements);
  part.section.record_elements =
      static_cast<std::uint32_t>(std::max<std::size_t>(1, record_elements));
  std::uint32_t shift = 0;
  while (block_records > 0 && (std::size_t{2} << shift) <= block_records) ++shift;
  part.section.block_shift = block_records > 0 ? shift : block_shift_for(record_bytes);
  const std::size_t block_bytes = record_bytes << part.section.block_shift;
  const auto* bytes = reinterpret_cast<const std::byte*>(part.bytes.data());
  for (std::size_t at = 0; at < part.bytes.size(); at += block_bytes)
    part.sums.push_back(
        section_checksum(bytes + at, std::min(block_bytes, part.bytes.size() - at)));
  part.section.checksum = section_checksum(reinterpret_cast<const std::byte*>(part.sums.data()),
                                           part.sums.size() * sizeof(std::uint64_t));
}

std::string SectionWriter::finish(std::uint32_t version, std::uint32_t words_per_state,
                                  std::uint64_t states, std::uint64_t transitions) {
  std::size_t offset = aligned(kHeaderBytes + kSectionBytes * parts_.size());
  for (Part& p : parts_) {
    p.section.offset = offset;
    offset = aligned(offset + p.bytes.size());
    if (p.section.block_shift != kWhole) {
      p.section.sums_offset = offset;
      offset = aligned(offset + p.sums.size() * sizeof(std::uint64_t));
    }
  }
  Header header{};
  header.magic = kTsMagic;
  header.version = version;
  header.byte_order = kByteOrder;
  header.file_bytes = offset;
  header.num_sections = static_cast<std::uint32_t>(parts_.size());
  header.words_per_state = words_per_state;
  header.num_states = states;
  header.num_transitions = transitions;
  std::string table;
  for (const Part& p : parts_)
    table.append(reinterpret_cast<const char*>(&p.section), kSectionBytes);
  header.table_checksum =
      section_checksum(reinterpret_cast<const std::byte*>(table.data()), table.size());
  header.header_checksum = section_checksum(reinterpret_cast<const std::byte*>(&header),
                                            offsetof(Header, header_checksum));
  std::string out(offset, '\0');
  std::memcpy(out.data(), &header, kHeaderBytes);
  std::memcpy(out.data() + kHeaderBytes, table.data(), table.size());
  for (const Part& p : parts_) {
    if (!p.bytes.empty())
      std::memcpy(out.data() + p.section.offset, p.bytes.data(), p.bytes.size());
    if (!p.sums.empty())
      std::memcpy(out.data() + p.section.sums_offset, p.sums.data(),
                  p.sums.size() * sizeof(std::uint64_t));
  }
  return out;
}

struct SectionReader::State {
  explicit State(const std::string& path) : file(path) {}
  MappedFile file;
  std::vector<Section> sections;
  std::vector<std::uint32_t> by_name;  // section numbers sorted by name
  // By-block sections: whether their block checksums were checked (on first touch).
  std::unique_ptr<std::atomic<std::uint8_t>[]> sums_checked;
  std::vector<std::unique_ptr<BlockCheck>> checks;
};

SectionReader::~SectionReader() = default;

const std::string& SectionReader::path() const { return state_->file.path(); }

namespace {

[[noreturn]] void fail_in(const std::string& path, const std::string& what) {
  throw InputError::in_file(path, what +
                                      " (a binary T' from `mars extend`, damaged or truncated? "
                                      "extend again)");
}

}  // namespace

void SectionReader::fail(const std::string& what) const { fail_in(path(), what); }

SectionReader::SectionReader(const std::string& path, std::uint32_t version)
    : state_(std::make_unique<State>(path)) {
  const auto bytes = state_->file.bytes();
  if (bytes.size() < kHeaderBytes)
    fail(fmt::format("{} bytes, shorter than the header", bytes.size()));
  Header h;
  std::memcpy(&h, bytes.data(), kHeaderBytes);
  if (h.magic != kTsMagic) fail("not a binary T' (wrong magic bytes)");
  if (h.byte_order != kByteOrder) fail("written on a machine of another byte order");
  if (h.version != version)
    throw InputError::in_file(
        path, fmt::format("binary T' format version {}, this mars reads version {}: written by "
                          "{} mars; extend the plan again with this one",
                          h.version, version, h.version < version ? "an older" : "a newer"));
  if (h.header_checksum != section_checksum(bytes.data(), offsetof(Header, header_checksum)))
    fail("header checksum mismatch");
  if (h.file_bytes != bytes.size())
    fail(fmt::format("{} bytes where the header says {}: truncated", bytes.size(), h.file_bytes));
  const std::size_t table_end = kHeaderBytes + kSectionBytes * std::size_t{h.num_sections};
  if (h.num_sections > 256 || table_end > bytes.size()) fail("section table out of the file");
  if (section_checksum(bytes.data() + kHeaderBytes, table_end - kHeaderBytes) != h.table_checksum)
    fail("section table checksum mismatch");
  for (std::uint32_t i = 0; i < h.num_sections; ++i) {
    Section s;
    std::memcpy(&s, bytes.data() + kHeaderBytes + kSectionBytes * i, kSectionBytes);
    s.name[kNameBytes - 1] = '\0';
    state_->sections.push_back(s);
  }
  auto& by_name = state_->by_name;
  for (std::uint32_t i = 0; i < h.num_sections; ++i) by_name.push_back(i);
  std::sort(by_name.begin(), by_name.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::strcmp(state_->sections[a].name, state_->sections[b].name) < 0;
  });
  state_->sums_checked = std::make_unique<std::atomic<std::uint8_t>[]>(h.num_sections);
  header_ = {h.version, h.words_per_state, h.num_states, h.num_transitions};
}

std::vector<SectionReader::Place> SectionReader::places() const {
  std::vector<Place> out;
  for (const Section& s : state_->sections)
    out.push_back(
        {s.name, s.offset, std::uint64_t{s.element_bytes} * s.count, s.block_shift != kWhole});
  return out;
}

SectionReader::Placed SectionReader::place(const char* name, std::size_t element_bytes,
                                           std::uint64_t count,
                                           std::uint64_t record_elements) const {
  const auto bytes = state_->file.bytes();
  const auto& by_name = state_->by_name;
  const auto found = std::lower_bound(
      by_name.begin(), by_name.end(), name,
      [&](std::uint32_t k, const char* n) { return std::strcmp(state_->sections[k].name, n) < 0; });
  if (found != by_name.end() && std::strcmp(state_->sections[*found].name, name) == 0) {
    const std::size_t k = *found;
    const Section& s = state_->sections[k];
    if (s.element_bytes != element_bytes)
      fail(fmt::format("section '{}': elements of {} bytes, expected {}", name, s.element_bytes,
                       element_bytes));
    if (count != kAnyCount && s.count != count)
      fail(fmt::format("section '{}': {} entries, expected {}", name, s.count, count));
    if (s.offset % 8 != 0 || s.offset > bytes.size() ||
        s.count > (bytes.size() - s.offset) / element_bytes)
      fail(fmt::format("section '{}' lies outside the file", name));
    if (s.block_shift != kWhole && record_elements != 0) {
      const std::uint64_t records = s.count / record_elements;
      if (s.record_elements != record_elements || s.count % record_elements != 0 ||
          s.block_shift > 40)
        fail(fmt::format("section '{}': records that do not fit its elements", name));
      const std::uint64_t sums = block_count(records, s.block_shift);
      if (s.sums_offset % 8 != 0 || s.sums_offset > bytes.size() ||
          sums > (bytes.size() - s.sums_offset) / sizeof(std::uint64_t))
        fail(fmt::format("section '{}': its block checksums lie outside the file", name));
    }
    return {k, bytes.data() + s.offset, s.count};
  }
  fail(fmt::format("section '{}' missing", name));
}

SectionReader::Placed SectionReader::checked_whole(const char* name, std::size_t element_bytes,
                                                   std::uint64_t count) const {
  const Placed p = place(name, element_bytes, count);
  const Section& s = state_->sections[p.section];
  if (s.block_shift != kWhole) fail(fmt::format("section '{}': expected one checksum", name));
  if (section_checksum(p.data, p.count * element_bytes) != s.checksum)
    fail(fmt::format("section '{}': checksum mismatch", name));
  return p;
}

void SectionReader::check_whole(const char* name) const {
  for (const Section& s : state_->sections)
    if (std::strcmp(s.name, name) == 0) {
      checked_whole(name, s.element_bytes, SectionReader::kAnyCount);
      return;
    }
  fail(fmt::format("section '{}' missing", name));
}

const BlockCheck* SectionReader::make_block_check(
    const Placed& p, std::function<void(std::size_t, std::size_t)> values) {
  const Section& s = state_->sections[p.section];
  if (s.block_shift == kWhole) fail(fmt::format("section '{}': expected block checksums", s.name));
  const std::uint64_t records = s.count / s.record_elements;
  State* state = state_.get();
  const std::size_t section = p.section;
  // What it captures stays small: the section is found again in the reader's table.
  auto verify = [state, section, values = std::move(values)](std::size_t first, std::size_t end) {
    const Section& s = state->sections[section];
    const std::byte* base = state->file.bytes().data();
    const std::size_t record_bytes = std::size_t{s.element_bytes} * s.record_elements;
    const std::uint64_t blocks = block_count(s.count / s.record_elements, s.block_shift);
    const auto* sums = reinterpret_cast<const std::uint64_t*>(base + s.sums_offset);
    if (state->sums_checked[section].load(std::memory_order_acquire) == 0) {
      if (section_checksum(reinterpret_cast<const std::byte*>(sums),
                           blocks * sizeof(std::uint64_t)) != s.checksum)
        fail_in(state->file.path(), fmt::format("section '{}': block checksums damaged", s.name));
      state->sums_checked[section].store(1, std::memory_order_release);
    }
    const std::size_t block = first >> s.block_shift;
    if (section_checksum(base + s.offset + first * record_bytes, (end - first) * record_bytes) !=
        sums[block])
      fail_in(state->file.path(), fmt::format("section '{}': checksum mismatch in records {} to {}",
                                              s.name, first, end - 1));
    values(first, end);
  };
  state_->checks.push_back(std::make_unique<BlockCheck>(static_cast<std::size_t>(records),
                                                        s.block_shift, std::move(verify)));
  return state_->checks.back().get();
}

}  // namespace mars::reactive
