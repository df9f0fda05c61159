// The one hash of the code base: a 64-bit mixer over a sequence of small integers (ids,
// packed state words, atom arguments). Every hash table in mars (the grounder's atoms, the
// state registry, the relaxation's operator keys, the validator's tuples, T') uses it, so a
// weakness found in one is fixed in all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mars {

// splitmix64's finaliser: spreads every input bit over the whole word.
constexpr std::uint64_t mix64(std::uint64_t h) {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

class Hasher {
 public:
  constexpr Hasher() = default;
  constexpr explicit Hasher(std::uint64_t seed) : h_(mix64(seed + kSeed)) {}

  constexpr void add(std::uint64_t value) {
    h_ ^= value + kSeed;
    h_ *= 0xbf58476d1ce4e5b9ULL;
    h_ ^= h_ >> 29;
  }
  template <typename Int>
  constexpr void add_all(std::span<const Int> values) {
    for (Int v : values) add(static_cast<std::uint64_t>(v));
  }
  constexpr std::uint64_t finish() const { return mix64(h_); }

 private:
  static constexpr std::uint64_t kSeed = 0x9e3779b97f4a7c15ULL;
  std::uint64_t h_ = kSeed;
};

template <typename Int>
constexpr std::uint64_t hash_values(std::span<const Int> values) {
  Hasher h(values.size());
  h.add_all(values);
  return h.finish();
}

// For std::unordered_map<std::vector<int>, V, SpanHash>.
struct SpanHash {
  template <typename Container>
  std::size_t operator()(const Container& values) const {
    return static_cast<std::size_t>(
        hash_values(std::span<const typename Container::value_type>(values)));
  }
};

}  // namespace mars
