// Domain look-ups and the typed object table.
#include <algorithm>
#include <functional>

#include "octoclear/pddl/task.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {

const ActionSchema* Domain::findAction(const std::string& n) const {
  for (const auto& a : actions)
    if (a.name == n) return &a;
  return nullptr;
}

const PredicateDecl* Domain::findPredicate(const std::string& n) const {
  for (const auto& p : predicates)
    if (p.name == n) return &p;
  return nullptr;
}

ObjectTable::ObjectTable(const Domain& domain, const Problem& problem) {
  type_names_.push_back("object");
  type_index_["object"] = 0;
  for (const auto& t : domain.types)
    if (!type_index_.count(t.name)) {
      type_index_[t.name] = static_cast<int>(type_names_.size());
      type_names_.push_back(t.name);
    }
  const std::size_t nt = type_names_.size();
  // parents[t] = direct parent types
  std::vector<std::vector<int>> parents(nt);
  for (const auto& t : domain.types)
    for (const auto& p : t.types) {
      auto it = type_index_.find(p);
      if (it == type_index_.end()) throw Error("type '" + p + "' (parent of '" + t.name + "') is not declared");
      parents[type_index_[t.name]].push_back(it->second);
    }
  // ancestors (including itself), cycle-safe
  std::vector<std::vector<bool>> anc(nt, std::vector<bool>(nt, false));
  for (std::size_t t = 0; t < nt; ++t) {
    std::vector<int> stack{static_cast<int>(t)};
    while (!stack.empty()) {
      int u = stack.back();
      stack.pop_back();
      if (anc[t][u]) continue;
      anc[t][u] = true;
      for (int p : parents[u]) stack.push_back(p);
    }
    anc[t][0] = true;
  }
  objects_of_type_.assign(nt, {});
  auto add = [&](const TypedName& o) {
    int idx;
    auto it = object_index_.find(o.name);
    if (it == object_index_.end()) {
      idx = static_cast<int>(objects_.size());
      object_index_[o.name] = idx;
      objects_.push_back(o.name);
      for (auto& m : member_) m.push_back(false);
    } else {
      idx = it->second;
    }
    std::vector<std::string> ts = o.types.empty() ? std::vector<std::string>{"object"} : o.types;
    for (const auto& tn : ts) {
      auto ti = type_index_.find(tn);
      if (ti == type_index_.end()) throw Error("type '" + tn + "' of object '" + o.name + "' is not declared");
      for (std::size_t a = 0; a < nt; ++a)
        if (anc[ti->second][a]) {
          auto& v = objects_of_type_[a];
          if (std::find(v.begin(), v.end(), idx) == v.end()) v.push_back(idx);
        }
    }
  };
  member_.assign(nt, {});
  for (const auto& c : domain.constants) add(c);
  for (const auto& o : problem.objects) add(o);
  for (std::size_t t = 0; t < nt; ++t) {
    member_[t].assign(objects_.size(), false);
    std::sort(objects_of_type_[t].begin(), objects_of_type_[t].end());
    for (int o : objects_of_type_[t]) member_[t][o] = true;
  }
}

int ObjectTable::find(const std::string& name) const {
  auto it = object_index_.find(name);
  return it == object_index_.end() ? -1 : it->second;
}

int ObjectTable::typeIndex(const std::string& t) const {
  auto it = type_index_.find(t);
  if (it == type_index_.end()) throw Error("type '" + t + "' is not declared");
  return it->second;
}

const std::vector<int>& ObjectTable::ofType(const std::string& type) const {
  return objects_of_type_[typeIndex(type)];
}

std::vector<int> ObjectTable::ofTypes(const std::vector<std::string>& types) const {
  if (types.empty()) return objects_of_type_[0];
  if (types.size() == 1) return ofType(types[0]);
  std::vector<int> out;
  for (const auto& t : types) {
    const auto& v = ofType(t);
    out.insert(out.end(), v.begin(), v.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool ObjectTable::hasType(int index, const std::vector<std::string>& types) const {
  if (types.empty()) return true;
  for (const auto& t : types)
    if (member_[typeIndex(t)][index]) return true;
  return false;
}

}  // namespace octoclear::pddl
