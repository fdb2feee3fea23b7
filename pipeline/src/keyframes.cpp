#include "penmime/pipeline/keyframes.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace penmime {
namespace {

KeyframeKind down_kind(Foot f) {
  return f == Foot::left ? KeyframeKind::left_down : KeyframeKind::right_down;
}
KeyframeKind up_kind(Foot f) {
  return f == Foot::left ? KeyframeKind::left_up : KeyframeKind::right_up;
}

bool is_down(KeyframeKind k) {
  return k == KeyframeKind::left_down || k == KeyframeKind::right_down;
}

// Modules whose examples mix gaits: walks lift a foot after the other lands,
// runs before it, so only the downs come in one order for all of them.
bool aligns_on_downs(ModuleKind m) {
  return m == ModuleKind::locomotion || m == ModuleKind::step_left || m == ModuleKind::step_right ||
         m == ModuleKind::step_back;
}

std::vector<ClipKeyframe> foot_keyframes(const std::vector<FootContact>& contacts, int first,
                                         int last, bool with_ups) {
  std::vector<ClipKeyframe> out;
  for (const FootContact& c : contacts) {
    if (c.first_frame > 0 && c.first_frame >= first && c.first_frame <= last)
      out.push_back({static_cast<double>(c.first_frame), down_kind(c.foot)});
    if (with_ups && c.last_frame + 1 >= first && c.last_frame + 1 < last)
      out.push_back({static_cast<double>(c.last_frame + 1), up_kind(c.foot)});
  }
  return out;
}

// Takeoff and landing around the longest span of [first, last] with no foot
// down that has a contact on both sides; nothing when there is none.
std::vector<ClipKeyframe> flight_keyframes(const std::vector<FootContact>& contacts, int first,
                                           int last) {
  int takeoff = -1, landing = -1;
  int down_until = -1;  // last frame covered by a contact seen so far (contacts sorted by start)
  for (const FootContact& c : contacts) {
    if (down_until >= first && c.first_frame > down_until + 1 && c.first_frame <= last &&
        c.first_frame - down_until > landing - takeoff) {
      takeoff = down_until;
      landing = c.first_frame;
    }
    down_until = std::max(down_until, c.last_frame);
  }
  if (takeoff < 0) return {};
  return {{static_cast<double>(takeoff), KeyframeKind::takeoff},
          {static_cast<double>(landing), KeyframeKind::landing}};
}

std::vector<KeyframeKind> kinds(const std::vector<ClipKeyframe>& keys) {
  std::vector<KeyframeKind> out;
  for (const ClipKeyframe& k : keys) out.push_back(k.kind);
  return out;
}

std::string name(KeyframeKind k) {
  return std::string(keyframe_name(k));
}

std::string frame_text(double frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", frame);
  return buf;
}

}  // namespace

std::vector<ClipKeyframe> propose_keyframes(ModuleKind module,
                                            const std::vector<FootContact>& contacts,
                                            int first_frame, int last_frame) {
  std::vector<FootContact> sorted = contacts;
  std::sort(sorted.begin(), sorted.end(), [](const FootContact& a, const FootContact& b) {
    return a.first_frame < b.first_frame;
  });
  std::vector<ClipKeyframe> out =
      is_jump(module) ? flight_keyframes(sorted, first_frame, last_frame)
                      : foot_keyframes(sorted, first_frame, last_frame, !aligns_on_downs(module));
  // At one frame a down comes before an up: the feet share the ground for an instant.
  std::sort(out.begin(), out.end(), [](const ClipKeyframe& a, const ClipKeyframe& b) {
    return a.frame != b.frame ? a.frame < b.frame : is_down(a.kind) > is_down(b.kind);
  });
  return out;
}

std::vector<KeyframeKind> module_sequence(const std::vector<ExampleKeyframes>& examples) {
  std::map<std::vector<KeyframeKind>, int> count;
  std::vector<KeyframeKind> best;
  int best_count = 0;
  for (const ExampleKeyframes& e : examples) {
    const std::vector<KeyframeKind> k = kinds(e.keyframes);
    if (const int n = ++count[k]; n > best_count) {
      best = k;
      best_count = n;
    }
  }
  return best;
}

std::vector<SequenceProblem> check_sequences(const std::vector<ExampleKeyframes>& examples) {
  const std::vector<KeyframeKind> expected = module_sequence(examples);
  std::vector<SequenceProblem> problems;
  for (const ExampleKeyframes& e : examples) {
    const auto& keys = e.keyframes;
    size_t i = 0;
    while (i < keys.size() && i < expected.size() && keys[i].kind == expected[i]) ++i;
    if (i < keys.size() && i < expected.size())
      problems.push_back({e.example, keys[i].frame,
                          "expected " + name(expected[i]) + ", found " + name(keys[i].kind) +
                              " at frame " + frame_text(keys[i].frame)});
    else if (i < expected.size()) {
      const double after = i > 0 ? keys[i - 1].frame : 0.0;
      problems.push_back({e.example, after,
                          "missing " + name(expected[i]) +
                              (i > 0 ? " after frame " + frame_text(after) : " (no keyframes)")});
    } else if (i < keys.size())
      problems.push_back({e.example, keys[i].frame,
                          "unexpected " + name(keys[i].kind) + " at frame " +
                              frame_text(keys[i].frame) + " after the end of the sequence"});
  }
  return problems;
}

}  // namespace penmime
