// The packed state pool and its hash table.
#include "state_registry.h"

#include <cstring>

namespace octoclear::pddl {

StateRegistry::StateRegistry(std::size_t words) : w_(words) { table_.assign(1024, -1); }

std::pair<int, bool> StateRegistry::insert(const Word* s) {
  if ((n_ + 1) * 2 > table_.size()) grow();
  std::size_t h = hash(s) & (table_.size() - 1);
  while (table_[h] >= 0) {
    if (std::memcmp(get(table_[h]), s, w_ * sizeof(Word)) == 0) return {table_[h], false};
    h = (h + 1) & (table_.size() - 1);
  }
  const int id = static_cast<int>(n_++);
  pool_.insert(pool_.end(), s, s + w_);
  table_[h] = id;
  return {id, true};
}

std::size_t StateRegistry::hash(const Word* s) const {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = 0; i < w_; ++i) {
    h ^= s[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  }
  return static_cast<std::size_t>(h ^ (h >> 33));
}

void StateRegistry::grow() {
  std::vector<int> t(table_.size() * 2, -1);
  for (std::size_t id = 0; id < n_; ++id) {
    std::size_t h = hash(get(static_cast<int>(id))) & (t.size() - 1);
    while (t[h] >= 0) h = (h + 1) & (t.size() - 1);
    t[h] = static_cast<int>(id);
  }
  table_.swap(t);
}

}  // namespace octoclear::pddl
