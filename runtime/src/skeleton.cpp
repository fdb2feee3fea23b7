#include "penmime/skeleton.h"

#include <algorithm>

namespace penmime {

int Skeleton::find(std::string_view name) const {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

int Skeleton::child_count(int joint) const {
  return static_cast<int>(std::count(parents.begin(), parents.end(), joint));
}

bool Skeleton::descends_from(int joint, int ancestor) const {
  if (joint < 0 || ancestor < 0) return false;
  for (int j = parents[joint]; j >= 0; j = parents[j])
    if (j == ancestor) return true;
  return false;
}

bool Skeleton::is_topologically_sorted() const {
  if (names.empty() || parents.size() != names.size() || rest_offsets.size() != names.size())
    return false;
  if (parents[0] != -1) return false;
  for (size_t j = 1; j < parents.size(); ++j)
    if (parents[j] < 0 || parents[j] >= static_cast<int>(j)) return false;
  return true;
}

}  // namespace penmime
