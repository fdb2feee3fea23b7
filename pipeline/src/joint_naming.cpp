#include "penmime/pipeline/joint_naming.h"

#include <algorithm>
#include <cctype>
#include <string_view>
#include <unordered_map>

namespace penmime {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The right-side counterpart of a left-side name, or "" when `name` carries no
// left marker. Markers: "Left" anywhere, "_L"/".L" at the end or before '_',
// a leading 'L' before an upper-case letter.
std::vector<std::string> right_counterparts(const std::string& name) {
  std::vector<std::string> out;
  for (size_t p = name.find("Left"); p != std::string::npos; p = name.find("Left", p + 1))
    out.push_back(name.substr(0, p) + "Right" + name.substr(p + 4));
  for (size_t p = name.find("left"); p != std::string::npos; p = name.find("left", p + 1))
    out.push_back(name.substr(0, p) + "right" + name.substr(p + 4));
  for (const char sep : {'_', '.', ' '}) {
    for (size_t p = name.find(sep); p != std::string::npos; p = name.find(sep, p + 1)) {
      const bool marker =
          p + 1 < name.size() && (name[p + 1] == 'L' || name[p + 1] == 'l') &&
          (p + 2 == name.size() || !std::isalpha(static_cast<unsigned char>(name[p + 2])));
      if (marker) {
        std::string r = name;
        r[p + 1] = name[p + 1] == 'L' ? 'R' : 'r';
        out.push_back(r);
      }
    }
  }
  if (name.size() > 1 && (name[0] == 'L' || name[0] == 'l') &&
      std::isupper(static_cast<unsigned char>(name[1])))
    out.push_back((name[0] == 'L' ? "R" : "r") + name.substr(1));
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> left_right_pairs(const Skeleton& skeleton) {
  std::unordered_map<std::string_view, int> index;  // first joint of each name, as find() gives
  for (int j = skeleton.joint_count() - 1; j >= 0; --j) index[skeleton.names[j]] = j;
  std::vector<std::pair<int, int>> pairs;
  for (int j = 0; j < skeleton.joint_count(); ++j)
    for (const std::string& r : right_counterparts(skeleton.names[j]))
      if (const auto it = index.find(r); it != index.end() && it->second != j) {
        const int k = it->second;
        pairs.emplace_back(j, k);
        break;
      }
  return pairs;
}

std::vector<int> joints_named_like(const Skeleton& skeleton,
                                   const std::vector<std::string>& parts) {
  std::vector<int> out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const std::string n = lower(skeleton.names[j]);
    if (std::any_of(parts.begin(), parts.end(),
                    [&](const std::string& p) { return n.find(p) != std::string::npos; }))
      out.push_back(j);
  }
  return out;
}

bool has_cmu_names(const Skeleton& skeleton) {
  return skeleton.find("LHipJoint") >= 0 && skeleton.find("lowerback") >= 0;
}

}  // namespace penmime
