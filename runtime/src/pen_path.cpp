#include "penmime/pen_path.h"

#include <algorithm>

namespace penmime {

void PenPath::start(const Eigen::Vector2f& p, double t) {
  head_ = 0;
  count_ = 1;
  ring_[0] = {p, 0, t};
}

void PenPath::extend(const Eigen::Vector2f& p, double t) {
  if (count_ == 0) return start(p, t);
  const Point& last = point(count_ - 1);
  const float step = (p - last.p).norm();
  if (!(step >= kSpacing)) return;
  const Point next{p, last.s + step, t};
  if (count_ == kCapacity) {
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
  ring_[(head_ + count_) % kCapacity] = next;
  ++count_;
}

// Binary search: the arc lengths grow along the ring.
int PenPath::index_at(float s) const {
  int lo = 0, hi = count_ - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (point(mid).s <= s)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

// Linear between the points around s: p_k + (s - s_k) / (s_k+1 - s_k) (p_k+1 - p_k).
Eigen::Vector2f PenPath::at(float s) const {
  const int k = index_at(s);
  if (k + 1 >= count_ || s <= point(k).s) return point(k).p;
  const Point &a = point(k), &b = point(k + 1);
  return a.p + (s - a.s) / (b.s - a.s) * (b.p - a.p);
}

// Each segment from the one at `from` to the one at `to`: q projected onto
// it, u = (q - a)·(b - a) / |b - a|², clamped to the segment and to [from, to].
float PenPath::nearest(const Eigen::Vector2f& q, float from, float to) const {
  if (count_ < 2) return begin();
  from = std::clamp(from, begin(), length());
  to = std::clamp(to, from, length());
  float best_s = from, best = (at(from) - q).squaredNorm();
  for (int k = index_at(from); k + 1 < count_ && point(k).s < to; ++k) {
    const Point &a = point(k), &b = point(k + 1);
    const Eigen::Vector2f ab = b.p - a.p;
    const float u = std::clamp((q - a.p).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
    const float s = std::clamp(a.s + u * (b.s - a.s), from, to);
    const float d = (at(s) - q).squaredNorm();
    if (d < best) {
      best = d;
      best_s = s;
    }
  }
  return best_s;
}

// (s_b - s_a) / (t_b - t_a) over the points a .. b drawn within the window.
float PenPath::drawn_speed(float s) const {
  const int k = index_at(s);
  int a = k, b = k;
  while (a > 0 && point(k).t - point(a - 1).t <= kSpeedWindow) --a;
  while (b + 1 < count_ && point(b + 1).t - point(k).t <= kSpeedWindow) ++b;
  if (a == b) {  // one point alone in its window: the segments on either side
    a = std::max(k - 1, 0);
    b = std::min(k + 1, count_ - 1);
  }
  const double seconds = point(b).t - point(a).t;
  return seconds > 0 ? float((point(b).s - point(a).s) / seconds) : 0.0f;
}

}  // namespace penmime
