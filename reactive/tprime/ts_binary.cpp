#include "reactive/tprime/ts_binary.h"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/hash.h"
#include "core/json_reader.h"
#include "reactive/tprime/ts_meta.h"

namespace mars::reactive {
namespace {

constexpr std::array<char, 8> kMagic = {'M', 'A', 'R', 'S', '-', 'T', 'S', '\x1a'};
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kSectionBytes = 48;
constexpr std::size_t kNameBytes = 16;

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
  std::uint32_t reserved;
  std::uint64_t offset;
  std::uint64_t count;
  std::uint64_t checksum;
};
static_assert(sizeof(Section) == kSectionBytes);

// Four independent lanes over 32-byte blocks (so the multiplies overlap), folded by the
// one hash of the code base: a few GB/s, which keeps checking cheap beside mapping.
std::uint64_t checksum(const std::byte* data, std::size_t size) {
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
  std::memcpy(&tail, data + i, size - i);
  h.add(tail);
  return h.finish();
}

std::size_t aligned(std::size_t n) { return (n + 7) & ~std::size_t{7}; }

// The sections, in file order, as one list: the writer and the reader walk it.
template <typename TS, typename F>
void for_each_array(TS& ts, F&& f) {
  f("out_begin", ts.out_begin);
  f("edge_to", ts.edge_to);
  f("edge_op", ts.edge_op);
  for_each_state_field(
      ts, [&](const char* name, auto& column, long long, long long) { f(name, column); });
}

class Writer {
 public:
  void add(const char* name, const void* data, std::size_t element_bytes, std::size_t count) {
    Section s{};
    std::strncpy(s.name, name, kNameBytes - 1);
    s.element_bytes = static_cast<std::uint32_t>(element_bytes);
    s.count = count;
    parts_.push_back({s, std::string(static_cast<const char*>(data), element_bytes * count)});
  }
  std::string finish(Header header) {
    std::size_t offset = aligned(kHeaderBytes + kSectionBytes * parts_.size());
    for (auto& [s, bytes] : parts_) {
      s.offset = offset;
      s.checksum = checksum(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
      offset = aligned(offset + bytes.size());
    }
    header.magic = kMagic;
    header.version = kTsBinaryVersion;
    header.byte_order = kByteOrder;
    header.file_bytes = offset;
    header.num_sections = static_cast<std::uint32_t>(parts_.size());
    std::string table;
    for (const auto& [s, bytes] : parts_)
      table.append(reinterpret_cast<const char*>(&s), kSectionBytes);
    header.table_checksum =
        checksum(reinterpret_cast<const std::byte*>(table.data()), table.size());
    header.header_checksum =
        checksum(reinterpret_cast<const std::byte*>(&header), offsetof(Header, header_checksum));
    std::string out(offset, '\0');
    std::memcpy(out.data(), &header, kHeaderBytes);
    std::memcpy(out.data() + kHeaderBytes, table.data(), table.size());
    for (const auto& [s, bytes] : parts_)
      std::memcpy(out.data() + s.offset, bytes.data(), bytes.size());
    return out;
  }

 private:
  std::vector<std::pair<Section, std::string>> parts_;
};

}  // namespace

std::string ts_to_binary(const TransitionSystem& ts) {
  Writer w;
  const std::string meta = ts_meta_to_json(ts).dump();
  w.add("meta", meta.data(), 1, meta.size());
  const auto storage = ts.states->storage();
  w.add("states", storage.data(), sizeof(planner::PackedWord), storage.size());
  const auto table = ts.states->table();
  w.add("state_table", table.data(), sizeof(planner::StateId), table.size());
  for_each_array(ts, [&](const char* name, const auto& column) {
    const auto span = column.span();
    w.add(name, span.data(), sizeof(typename std::decay_t<decltype(column)>::value_type),
          span.size());
  });
  Header header{};
  header.words_per_state = static_cast<std::uint32_t>(ts.packer->num_words());
  header.num_states = static_cast<std::uint64_t>(ts.num_states());
  header.num_transitions = static_cast<std::uint64_t>(ts.num_transitions());
  return w.finish(header);
}

bool is_ts_binary_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  return in.read(magic.data(), magic.size()) && magic == kMagic;
}

namespace {

class Reader {
 public:
  explicit Reader(std::shared_ptr<const MappedFile> file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError::in_file(file_->path(), what +
                                                 " (a binary T' from `mars extend`, damaged or "
                                                 "truncated? extend again)");
  }

  const Header& header() {
    const auto bytes = file_->bytes();
    if (bytes.size() < kHeaderBytes)
      fail(fmt::format("{} bytes, shorter than the header", bytes.size()));
    std::memcpy(&header_, bytes.data(), kHeaderBytes);
    if (header_.magic != kMagic) fail("not a binary T' (wrong magic bytes)");
    if (header_.byte_order != kByteOrder) fail("written on a machine of another byte order");
    if (header_.version != kTsBinaryVersion)
      fail(fmt::format("format version {}, this mars reads {}", header_.version, kTsBinaryVersion));
    if (header_.header_checksum != checksum(bytes.data(), offsetof(Header, header_checksum)))
      fail("header checksum mismatch");
    if (header_.file_bytes != bytes.size())
      fail(fmt::format("{} bytes where the header says {}: truncated", bytes.size(),
                       header_.file_bytes));
    const std::size_t table_end = kHeaderBytes + kSectionBytes * std::size_t{header_.num_sections};
    if (header_.num_sections > 64 || table_end > bytes.size())
      fail("section table out of the file");
    if (checksum(bytes.data() + kHeaderBytes, table_end - kHeaderBytes) != header_.table_checksum)
      fail("section table checksum mismatch");
    for (std::uint32_t i = 0; i < header_.num_sections; ++i) {
      Section s;
      std::memcpy(&s, bytes.data() + kHeaderBytes + kSectionBytes * i, kSectionBytes);
      s.name[kNameBytes - 1] = '\0';
      sections_.push_back(s);
    }
    return header_;
  }

  // The section's bytes, checked for place, element size, count and checksum.
  template <typename T>
  std::span<const T> section(const char* name, std::uint64_t expected_count) const {
    for (const Section& s : sections_) {
      if (std::strcmp(s.name, name) != 0) continue;
      if (s.element_bytes != sizeof(T))
        fail(fmt::format("section '{}': elements of {} bytes, expected {}", name, s.element_bytes,
                         sizeof(T)));
      if (expected_count != kAnyCount && s.count != expected_count)
        fail(fmt::format("section '{}': {} entries, expected {}", name, s.count, expected_count));
      const auto bytes = file_->bytes();
      if (s.offset % 8 != 0 || s.offset > bytes.size() ||
          s.count > (bytes.size() - s.offset) / sizeof(T))
        fail(fmt::format("section '{}' lies outside the file", name));
      const std::byte* data = bytes.data() + s.offset;
      if (checksum(data, s.count * sizeof(T)) != s.checksum)
        fail(fmt::format("section '{}': checksum mismatch", name));
      return {reinterpret_cast<const T*>(data), static_cast<std::size_t>(s.count)};
    }
    fail(fmt::format("section '{}' missing", name));
  }

  static constexpr std::uint64_t kAnyCount = ~std::uint64_t{0};

 private:
  std::shared_ptr<const MappedFile> file_;
  Header header_{};
  std::vector<Section> sections_;
};

// Every value in [lo, hi]: a branch-free min/max pass (vectorized), then the first
// offender named when there is one.
template <typename T>
void check_values(const Reader& r, const char* name, std::span<const T> values, long long lo,
                  long long hi) {
  if (values.empty()) return;
  T min = values[0], max = values[0];
  for (T v : values) {
    min = v < min ? v : min;
    max = v > max ? v : max;
  }
  if (static_cast<long long>(min) >= lo && static_cast<long long>(max) <= hi) return;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (static_cast<long long>(values[i]) < lo || static_cast<long long>(values[i]) > hi)
      r.fail(fmt::format("section '{}'[{}]: {} is out of range [{}, {}]", name, i,
                         static_cast<long long>(values[i]), lo, hi));
}

}  // namespace

TransitionSystem read_ts_binary(const std::string& path) {
  auto file = std::make_shared<const MappedFile>(path);
  Reader r(file);
  const Header& header = r.header();
  TransitionSystem ts;
  ts.mapping = file;

  const auto meta_bytes = r.section<char>("meta", Reader::kAnyCount);
  const std::string meta_text(meta_bytes.data(), meta_bytes.size());
  try {
    const nlohmann::json meta = parse_json_text(meta_text, path + " (meta)");
    const JsonReader in(path + " (meta)");
    ts_meta_from_json(meta, in, ts);
    if (in.integer64(in.member(meta, "num_states", ""), "num_states") !=
        static_cast<long long>(header.num_states))
      in.fail("num_states", "differs from the header's");
  } catch (const JsonKeyError& e) {
    throw locate_json_error(e, meta_text);
  }
  std::vector<int> sizes;
  for (const sas::Variable& v : ts.task.variables) sizes.push_back(v.domain_size());
  ts.packer = std::make_unique<planner::IntPacker>(sizes);
  const std::uint64_t count = header.num_states;
  const std::uint64_t words = static_cast<std::uint64_t>(ts.packer->num_words());
  if (header.words_per_state != words)
    r.fail(
        fmt::format("{} words per state, the task packs into {}", header.words_per_state, words));
  if (count > (1ULL << 31) - 1 || header.num_transitions > (1ULL << 40))
    r.fail("implausible sizes in the header");

  const auto storage = r.section<planner::PackedWord>("states", count * words);
  // Every packed value must be a value of its variable; a variable whose domain fills its
  // bits cannot hold any other, so only the others are read.
  std::vector<int> partial;
  for (int v = 0; v < ts.task.num_variables(); ++v)
    if ((sizes[v] & (sizes[v] - 1)) != 0) partial.push_back(v);
  for (std::uint64_t s = 0; s < count; ++s) {
    const planner::PackedWord* packed = storage.data() + s * words;
    for (int v : partial)
      if (ts.packer->get(packed, v) >= sizes[v])
        r.fail(fmt::format("section 'states': state {} has value {} for variable {} of {} values",
                           s, ts.packer->get(packed, v), v, sizes[v]));
  }
  const auto table = r.section<planner::StateId>("state_table", Reader::kAnyCount);
  if (table.size() <= count || (table.size() & (table.size() - 1)) != 0)
    r.fail("section 'state_table': its size is not a power of two above the state count");
  check_values(r, "state_table", table, -1, static_cast<long long>(count) - 1);
  ts.states = std::make_unique<planner::StateRegistry>(*ts.packer, storage, table);
  for (int id : ts.plan_state_ids)
    if (static_cast<std::uint64_t>(id) >= count) r.fail("a plan state id is out of range");

  const long long edges = static_cast<long long>(header.num_transitions);
  const long long ops = ts.task.num_operators();
  auto out_begin = r.section<long long>("out_begin", count + 1);
  if (out_begin[0] != 0 || out_begin[count] != edges)
    r.fail("section 'out_begin': does not span the transitions");
  for (std::uint64_t s = 0; s < count; ++s)
    if (out_begin[s + 1] < out_begin[s]) r.fail("section 'out_begin': not increasing");
  ts.out_begin.view(out_begin);
  auto edge_to = r.section<int>("edge_to", static_cast<std::uint64_t>(edges));
  check_values(r, "edge_to", edge_to, 0, static_cast<long long>(count) - 1);
  ts.edge_to.view(edge_to);
  auto edge_op = r.section<int>("edge_op", static_cast<std::uint64_t>(edges));
  check_values(r, "edge_op", edge_op, 0, ops - 1);
  ts.edge_op.view(edge_op);
  for_each_state_field(ts, [&](const char* name, auto& column, long long lo, long long hi) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    const auto values = r.section<T>(name, count);
    check_values(r, name, values, lo, hi);
    column.view(values);
  });
  return ts;
}

}  // namespace mars::reactive
