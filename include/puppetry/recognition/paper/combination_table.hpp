// puppetry — CombinationTable: the stored powerset lookup table of (motion, g_MC, g_U) entries,
// entry 0 the empty set (DM); paper Sect. 4.3 (size ν·2^μ − (ν−1)) and Sect. 4.4 ("combinations[index]").
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <cstdint>
#include <string>
#include <vector>

#if defined(__BMI2__)
#include <immintrin.h>
#endif

namespace puppetry {

/// Compacts the bits of `x` selected by `mask` into the low bits (x86 PEXT; portable fallback
/// loops over the set bits of mask).
inline std::uint32_t pext_u32(std::uint32_t x, std::uint32_t mask) {
#if defined(__BMI2__)
  return _pext_u32(x, mask);
#else
  std::uint32_t r = 0;
  for (std::uint32_t bit = 1; mask; bit <<= 1) {
    const std::uint32_t low = mask & (~mask + 1u);  // lowest set bit of mask
    if (x & low) r |= bit;
    mask &= mask - 1u;
  }
  return r;
#endif
}

/// Inverse of pext_u32: scatters the low bits of `x` onto the set bits of `mask` (x86 PDEP).
inline std::uint32_t pdep_u32(std::uint32_t x, std::uint32_t mask) {
#if defined(__BMI2__)
  return _pdep_u32(x, mask);
#else
  std::uint32_t r = 0;
  for (std::uint32_t bit = 1; mask; bit <<= 1) {
    const std::uint32_t low = mask & (~mask + 1u);
    if (x & bit) r |= low;
    mask &= mask - 1u;
  }
  return r;
#endif
}

inline int popcount_u32(std::uint32_t x) {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_popcount(x);
#else
  int n = 0;
  for (; x; x &= x - 1u) ++n;
  return n;
#endif
}

/// Index of the lowest set bit (x != 0).
inline int ctz_u32(std::uint32_t x) {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_ctz(x);
#else
  int n = 0;
  for (; !(x & 1u); x >>= 1) ++n;
  return n;
#endif
}

/// Index of the highest set bit (x != 0).
inline int highest_bit_u32(std::uint32_t x) {
#if defined(__GNUC__) || defined(__clang__)
  return 31 - __builtin_clz(x);
#else
  int n = -1;
  for (; x; x >>= 1) ++n;
  return n;
#endif
}

/// One table entry: the motion, the joints the clip explains (g_MC = S) and the active joints the
/// performer drives (g_U = active(motion) \ S). Entry 0 is {-1, 0, 0}: direct manipulation.
struct Combination {
  int motion = -1;
  JointMask g_mc = 0;
  JointMask g_u = 0;
};

/// The table. Layout: entry 0 = the empty set; then motion 0's entries, motion 1's, ... Motion i's
/// non-empty subsets S of active(i) are stored at offset(i) + rank(S) - 1, where rank(S) =
/// pext(S, active(i)) in 1 .. 2^|active(i)| - 1 (the subset's bits compacted over the motion's
/// active joints). So index_of(motion, S) is O(1) and ascending index within a motion is
/// ascending rank. Masks over up to 32 joints; a motion may have up to 30 active joints (the
/// table stores every entry: 2^n entries for n active joints).
class CombinationTable {
 public:
  CombinationTable() : entries_(1) {}

  /// From one active mask per motion (MotionLabels::active_masks()). Throws puppetry::Error on
  /// a motion with no active joint or more than kMaxActive.
  explicit CombinationTable(const std::vector<JointMask>& active) : active_(active) {
    std::uint64_t total = 1;
    for (std::size_t i = 0; i < active_.size(); ++i) {
      const int n = popcount_u32(active_[i]);
      if (n == 0) throw Error("CombinationTable: motion " + std::to_string(i) + " has no active joint");
      if (n > kMaxActive)
        throw Error("CombinationTable: motion " + std::to_string(i) + " has " + std::to_string(n) + " active joints (at most " +
                    std::to_string(kMaxActive) + ")");
      total += (std::uint64_t(1) << n) - 1u;
    }
    if (total > (std::uint64_t(1) << 31)) throw Error("CombinationTable: " + std::to_string(total) + " entries do not fit an int index");
    entries_.reserve(static_cast<std::size_t>(total));
    entries_.emplace_back();
    offsets_.reserve(active_.size() + 1);
    for (std::size_t i = 0; i < active_.size(); ++i) {
      offsets_.push_back(static_cast<int>(entries_.size()));
      const std::uint32_t count = (std::uint32_t(1) << popcount_u32(active_[i])) - 1u;
      for (std::uint32_t r = 1; r <= count; ++r) {
        Combination c;
        c.motion = static_cast<int>(i);
        c.g_mc = pdep_u32(r, active_[i]);
        c.g_u = active_[i] & ~c.g_mc;
        entries_.push_back(c);
      }
    }
    offsets_.push_back(static_cast<int>(entries_.size()));
  }

  static constexpr int kMaxActive = 30;

  /// Number of entries, the empty set stored once: Σ_i (2^|active(i)| − 1) + 1.
  int size() const { return static_cast<int>(entries_.size()); }
  /// Σ_i 2^|active(i)|: the count before the repeated empty sets are removed (Table 1's "(480)").
  std::int64_t size_with_repeated_empty_sets() const { return std::int64_t(size()) + motions() - 1; }
  /// The formula of Sect. 4.3 for a label set: Σ_i (2^|active(i)| − 1) + 1.
  static std::int64_t expected_size(const std::vector<JointMask>& active) {
    std::int64_t s = 1;
    for (JointMask a : active) s += (std::int64_t(1) << popcount_u32(a)) - 1;
    return s;
  }

  int motions() const { return static_cast<int>(active_.size()); }
  JointMask active(int motion) const { return active_[static_cast<std::size_t>(motion)]; }
  const std::vector<JointMask>& active_masks() const { return active_; }
  /// First index of motion's entries (its single-joint subset of the lowest active joint).
  int offset(int motion) const { return offsets_[static_cast<std::size_t>(motion)]; }
  /// One past motion's last entry.
  int end(int motion) const { return offsets_[static_cast<std::size_t>(motion) + 1]; }

  const Combination& operator[](int index) const { return entries_[static_cast<std::size_t>(index)]; }
  const Combination& at(int index) const {
    if (index < 0 || index >= size()) throw Error("CombinationTable: index " + std::to_string(index) + " out of range (size " + std::to_string(size()) + ")");
    return entries_[static_cast<std::size_t>(index)];
  }
  const std::vector<Combination>& entries() const { return entries_; }

  /// O(1) address of (motion, S): offset(motion) + pext(S, active(motion)) − 1; 0 for S = 0 (DM).
  /// Precondition: S ⊆ active(motion), 0 <= motion < motions() (checked by checked_index_of).
  int index_of(int motion, JointMask subset) const {
    if (subset == 0) return 0;
    const std::size_t i = static_cast<std::size_t>(motion);
    return offsets_[i] + static_cast<int>(pext_u32(subset, active_[i])) - 1;
  }
  int checked_index_of(int motion, JointMask subset) const {
    if (motion < 0 || motion >= motions())
      throw Error("CombinationTable: motion " + std::to_string(motion) + " out of range (" + std::to_string(motions()) + " motions)");
    if (subset & ~active(motion))
      throw Error("CombinationTable: mask " + std::to_string(subset) + " is not a subset of motion " + std::to_string(motion) +
                  "'s active joints " + std::to_string(active(motion)));
    return index_of(motion, subset);
  }

 private:
  std::vector<JointMask> active_;
  std::vector<int> offsets_;  // motions()+1 entries
  std::vector<Combination> entries_;
};

}  // namespace puppetry
