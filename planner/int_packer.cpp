#include "planner/int_packer.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"

namespace mars::planner {

namespace {
int bits_for(int domain_size) {
  int bits = 1;
  while (bits < 31 && (1 << bits) < domain_size) ++bits;
  return bits;
}
}  // namespace

IntPacker::IntPacker(const std::vector<int>& domain_sizes) : slots_(domain_sizes.size()) {
  // First fit by decreasing width keeps the words full without straddling.
  std::vector<int> order(domain_sizes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return bits_for(domain_sizes[a]) > bits_for(domain_sizes[b]);
  });
  std::vector<int> used;  // bits used per word
  for (int var : order) {
    if (domain_sizes[var] < 1) throw InternalError("int packer: empty variable domain");
    const int bits = bits_for(domain_sizes[var]);
    int word = 0;
    while (word < static_cast<int>(used.size()) && used[word] + bits > 32) ++word;
    if (word == static_cast<int>(used.size())) used.push_back(0);
    Slot& slot = slots_[var];
    slot.word = word;
    slot.shift = used[word];
    const PackedWord ones = bits == 32 ? ~PackedWord{0} : ((PackedWord{1} << bits) - 1);
    slot.mask = ones << slot.shift;
    used[word] += bits;
  }
  num_words_ = std::max(1, static_cast<int>(used.size()));
}

void IntPacker::pack(const std::vector<int>& values, PackedWord* buffer) const {
  std::fill(buffer, buffer + num_words_, PackedWord{0});
  for (int var = 0; var < num_variables(); ++var) set(buffer, var, values[var]);
}

void IntPacker::unpack(const PackedWord* buffer, std::vector<int>& values) const {
  values.resize(slots_.size());
  for (int var = 0; var < num_variables(); ++var) values[var] = get(buffer, var);
}

}  // namespace mars::planner
