#include "penmime/pipeline/segmentation.h"

#include <algorithm>

namespace penmime {
namespace {

std::vector<int> landings(const std::vector<FootContact>& contacts, Foot foot) {
  std::vector<int> out;
  for (const FootContact& c : contacts)
    if (c.foot == foot && c.first_frame > 0) out.push_back(c.first_frame);
  std::sort(out.begin(), out.end());
  return out;
}

Foot other(Foot f) {
  return f == Foot::left ? Foot::right : Foot::left;
}

}  // namespace

std::vector<FrameRange> segment_cycles(const std::vector<FootContact>& contacts,
                                       std::optional<Foot> foot) {
  if (!foot) {
    const std::vector<int> l = landings(contacts, Foot::left), r = landings(contacts, Foot::right);
    if (l.empty() && r.empty()) return {};
    foot = r.empty() || (!l.empty() && l.front() < r.front()) ? Foot::left : Foot::right;
  }
  const std::vector<int> own = landings(contacts, *foot), others = landings(contacts, other(*foot));
  std::vector<FrameRange> out;
  for (size_t i = 0; i + 1 < own.size(); ++i) {
    const auto inside = std::count_if(others.begin(), others.end(),
                                      [&](int f) { return f > own[i] && f < own[i + 1]; });
    if (inside == 1) out.push_back({own[i], own[i + 1]});
  }
  return out;
}

}  // namespace penmime
