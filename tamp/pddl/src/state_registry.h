#pragma once
// Internal: search states as bitsets over the fluent facts of a grounded task, all stored
// packed in one pool and deduplicated by an open-addressing hash table. A state is named by
// its id (the order of first insertion), which every search uses as its index.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace octoclear::pddl {

/// One 64-bit word of a state bitset.
using Word = std::uint64_t;

/// Whether fact `f` holds in state `s`.
inline bool test(const Word* s, int f) { return (s[f >> 6] >> (f & 63)) & 1u; }
/// Makes fact `f` true in `s`.
inline void set(Word* s, int f) { s[f >> 6] |= Word{1} << (f & 63); }
/// Makes fact `f` false in `s`.
inline void clr(Word* s, int f) { s[f >> 6] &= ~(Word{1} << (f & 63)); }

/// All states seen by a search, packed; inserting a known state returns its id.
class StateRegistry {
 public:
  /// States of `words` 64-bit words each.
  explicit StateRegistry(std::size_t words);
  /// Words per state.
  std::size_t words() const { return w_; }
  /// Number of distinct states stored.
  std::size_t size() const { return n_; }
  /// The bits of state `id`; valid until the next insert.
  const Word* get(int id) const { return &pool_[static_cast<std::size_t>(id) * w_]; }
  /// Bytes held by the pool and the hash table.
  std::size_t bytes() const { return pool_.capacity() * sizeof(Word) + table_.size() * sizeof(int); }
  /// Stores `s` unless present; returns (id, whether it was new).
  std::pair<int, bool> insert(const Word* s);

 private:
  std::size_t w_;
  std::size_t n_ = 0;
  std::vector<Word> pool_;
  std::vector<int> table_;
  std::size_t hash(const Word* s) const;
  void grow();
};

}  // namespace octoclear::pddl
