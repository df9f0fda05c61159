// Packs one small integer per SAS+ variable into 32-bit words, each variable taking
// ceil(log2(domain size)) bits and never straddling two words (as Fast Downward's int
// packer), so a state of a typical task fits in a handful of words.
#pragma once

#include <cstdint>
#include <vector>

namespace mars::planner {

using PackedWord = std::uint32_t;

class IntPacker {
 public:
  explicit IntPacker(const std::vector<int>& domain_sizes);

  int num_words() const { return num_words_; }
  int num_variables() const { return static_cast<int>(slots_.size()); }

  int get(const PackedWord* buffer, int var) const {
    const Slot& s = slots_[var];
    return static_cast<int>((buffer[s.word] & s.mask) >> s.shift);
  }
  void set(PackedWord* buffer, int var, int value) const {
    const Slot& s = slots_[var];
    buffer[s.word] = (buffer[s.word] & ~s.mask) | (static_cast<PackedWord>(value) << s.shift);
  }

  void pack(const std::vector<int>& values, PackedWord* buffer) const;
  void unpack(const PackedWord* buffer, std::vector<int>& values) const;

 private:
  struct Slot {
    int word = 0;
    int shift = 0;
    PackedWord mask = 0;
  };
  std::vector<Slot> slots_;
  int num_words_ = 0;
};

}  // namespace mars::planner
