// BVH reader (DESIGN §3): any channel order per joint, 3- or 6-channel
// joints, End Sites, tabs, CRLF, exponent notation, any frame time.
// Position channels replace a joint's OFFSET (the Bandai-Namco files give
// every joint six channels whose positions equal the OFFSET).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <span>
#include <unordered_set>

#include "penmime/input_file.h"
#include "penmime/input_limits.h"
#include "penmime/name_rules.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

enum class Channel : uint8_t {
  x_position,
  y_position,
  z_position,
  x_rotation,
  y_rotation,
  z_rotation
};

constexpr std::string_view kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                              "Xrotation", "Yrotation", "Zrotation"};

std::string_view channel_name(Channel c) {
  return kChannelNames[static_cast<int>(c)];
}

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
  std::vector<Channel> channels;
  bool end_site = false;
};

// `s` in single quotes, as every message shows file text.
std::string quoted(std::string_view s) {
  std::string q(1, '\'');
  q.append(s).push_back('\'');
  return q;
}

enum class NumberError { none, not_a_number, non_finite, out_of_range };

// Parses the whole token as a number, accepting a leading '+'. It parses as
// double so that values too small for a float (1e-50) read as 0, not as errors.
NumberError parse_number(std::string_view token, double& value) {
  if (token.starts_with('+')) {
    token.remove_prefix(1);
    if (token.starts_with('-')) return NumberError::not_a_number;
  }
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::invalid_argument || end != token.data() + token.size())
    return NumberError::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberError::out_of_range;
  if (!std::isfinite(value)) return NumberError::non_finite;
  if (std::abs(value) > std::numeric_limits<float>::max()) return NumberError::out_of_range;
  return NumberError::none;
}

// The reason for an error about `token`, which should have been `what`.
std::string number_problem(NumberError e, const std::string& what, std::string_view token) {
  switch (e) {
    case NumberError::non_finite:
      return "non-finite " + what + " " + quoted(token);
    case NumberError::out_of_range:
      return what + " out of range: " + quoted(token);
    default:
      return what + " is not a number: " + quoted(token);
  }
}

// Splits text into whitespace-separated tokens, tracking line numbers.
// '\r' counts as whitespace, so CRLF and mixed line endings read alike.
class Tokenizer {
 public:
  Tokenizer(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  // The line of the next token once at_end() has been asked, else of the last one.
  int line() const { return line_; }
  // The line of the last token read: where an error at the end of the file points.
  int token_line() const { return token_line_; }
  size_t position() const { return pos_; }

  std::string_view next() {
    skip_space();
    token_line_ = line_;
    const size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::string_view peek() {
    const size_t pos = pos_;
    const int line = line_, token_line = token_line_;
    const std::string_view t = next();
    pos_ = pos, line_ = line, token_line_ = token_line;
    return t;
  }
  // The next token, which must exist; `what` says what was expected.
  std::string_view expect_token(const std::string& what) {
    if (at_end()) fail_at(token_line_, "unexpected end of file, expected " + what);
    return next();
  }
  // The next token must be `keyword`; `shown` is how the error message names it.
  void expect(std::string_view keyword, std::string_view shown = {}) {
    const std::string name = quoted(shown.empty() ? keyword : shown);
    const std::string_view t = expect_token(name);
    if (t != keyword) fail("expected " + name + ", found " + quoted(t));
  }
  float expect_number(const std::string& what) {
    const std::string_view t = expect_token(what);
    double v;
    if (const NumberError e = parse_number(t, v); e != NumberError::none)
      fail(number_problem(e, what, t));
    return static_cast<float>(v);
  }
  // The current line must end here: the next token, if any, is on a later line.
  void expect_line_end(const std::string& after) {
    const int line = line_;
    if (!at_end() && line_ == line) fail("unexpected " + quoted(peek()) + " after " + after);
  }
  [[noreturn]] void fail(const std::string& reason) const { fail_at(line_, reason); }
  [[noreturn]] void fail_at(int line, const std::string& reason) const {
    throw_import_error(path_, line, reason);
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& path_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 0;
};

Channel parse_channel(Tokenizer& tok) {
  const std::string_view t = tok.expect_token("a channel name");
  for (size_t k = 0; k < std::size(kChannelNames); ++k)
    if (t == kChannelNames[k]) return static_cast<Channel>(k);
  tok.fail("unknown channel " + quoted(t));
}

bool is_channel_name(std::string_view t) {
  return std::find(std::begin(kChannelNames), std::end(kChannelNames), t) !=
         std::end(kChannelNames);
}

void parse_offset(Tokenizer& tok, BvhJoint& joint) {
  tok.expect("OFFSET");
  for (int k = 0; k < 3; ++k) joint.offset[k] = tok.expect_number("OFFSET value");
}

// "CHANNELS n name...": the names must be on the CHANNELS line, so a count
// that disagrees with them is reported there rather than on the next line.
void parse_channels(Tokenizer& tok, BvhJoint& joint) {
  tok.expect("CHANNELS");
  const int line = tok.line();
  const std::string_view count_token = tok.expect_token("a channel count");
  int count = -1;
  const auto [end, ec] =
      std::from_chars(count_token.data(), count_token.data() + count_token.size(), count);
  if (ec != std::errc() || end != count_token.data() + count_token.size() || count < 0 || count > 6)
    tok.fail("channel count must be 0 to 6, found " + quoted(count_token));
  const std::string declared = "CHANNELS " + std::to_string(count);
  unsigned seen = 0;
  for (int k = 0; k < count; ++k) {
    if (tok.at_end() || tok.line() != line)
      tok.fail_at(line,
                  declared + " lists " + std::to_string(k) + (k == 1 ? " channel" : " channels"));
    const Channel c = parse_channel(tok);
    if (seen & (1u << static_cast<int>(c)))
      tok.fail("channel " + quoted(channel_name(c)) + " listed twice");
    seen |= 1u << static_cast<int>(c);
    joint.channels.push_back(c);
  }
  if (!tok.at_end() && tok.line() == line && is_channel_name(tok.peek()))
    tok.fail_at(line, declared + " lists more than " + std::to_string(count) + " channels");
}

// The name after ROOT or JOINT, on the keyword's line: a '{' there, or
// nothing, means the name is missing.
std::string parse_joint_name(Tokenizer& tok, std::string_view keyword) {
  const int line = tok.line();
  const std::string missing = std::string(keyword) + " without a name";
  if (tok.at_end() || tok.line() != line) tok.fail_at(line, missing);
  const std::string_view name = tok.next();
  if (name == "{" || name == "}") tok.fail(missing);
  if (const std::string problem = name_problem(name); !problem.empty())
    tok.fail(std::string(keyword) + "'s name " + problem);
  return std::string(name);
}

// Parses "{ OFFSET ... CHANNELS ... (JOINT|End Site)* }" for the joint just
// named, `depth` joints below the root. The limits keep the recursion's stack
// and the skeleton's size bounded whatever the file holds.
void parse_joint_body(Tokenizer& tok, std::vector<BvhJoint>& joints, int index, int depth,
                      std::unordered_set<std::string>& names) {
  if (depth >= kMaxHierarchyDepth)
    tok.fail("the hierarchy is more than " + std::to_string(kMaxHierarchyDepth) +
             " joints deep (the limit)");
  if (joints.size() > size_t(kMaxJoints))
    tok.fail("more than " + std::to_string(kMaxJoints) + " joints (the limit)");
  tok.expect("{");
  parse_offset(tok, joints[index]);
  if (joints[index].end_site) {
    tok.expect("}");
    return;
  }
  parse_channels(tok, joints[index]);
  for (;;) {
    const std::string_view t = tok.expect_token("'JOINT', 'End Site' or '}'");
    if (t == "}") break;
    BvhJoint child;
    child.parent = index;
    if (t == "JOINT") {
      child.name = parse_joint_name(tok, t);
    } else if (t == "End") {
      tok.expect("Site", "End Site");
      child.name = joints[index].name + "_end";
      child.end_site = true;
    } else if (t == "ROOT") {
      tok.fail("ROOT inside a joint (missing '}'?)");
    } else {
      tok.fail("unknown keyword " + quoted(t));
    }
    if (!names.insert(child.name).second) tok.fail("duplicate joint name " + quoted(child.name));
    joints.push_back(std::move(child));
    parse_joint_body(tok, joints, static_cast<int>(joints.size()) - 1, depth + 1, names);
  }
}

std::vector<BvhJoint> parse_hierarchy(Tokenizer& tok) {
  if (tok.at_end()) tok.fail_at(0, "empty file");
  tok.expect("HIERARCHY");
  tok.expect("ROOT");
  std::vector<BvhJoint> joints(1);
  joints[0].name = parse_joint_name(tok, "ROOT");
  std::unordered_set<std::string> names{joints[0].name};
  parse_joint_body(tok, joints, 0, 0, names);
  if (tok.at_end()) tok.fail_at(tok.token_line(), "no MOTION section after the hierarchy");
  const std::string_view t = tok.next();
  if (t == "ROOT") tok.fail("multiple roots are not supported");
  if (t != "MOTION") tok.fail("expected 'MOTION', found " + quoted(t));
  return joints;
}

// "Frames: N" and "Frame Time: s".
struct MotionHeader {
  int frames = 0;
  double frame_time = 0;
  int frame_time_line = 0;  // frame lines follow it
};

MotionHeader parse_motion_header(Tokenizer& tok) {
  MotionHeader h;
  tok.expect("Frames:");
  const std::string_view n = tok.expect_token("a frame count");
  const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), h.frames);
  if (ec != std::errc() || end != n.data() + n.size() || h.frames < 1)
    tok.fail("frame count must be a positive integer, found " + quoted(n));
  tok.expect("Frame", "Frame Time:");
  tok.expect("Time:", "Frame Time:");
  const std::string_view ft = tok.expect_token("a frame time");
  if (const NumberError e = parse_number(ft, h.frame_time); e != NumberError::none)
    tok.fail(number_problem(e, "frame time", ft));
  if (!(h.frame_time > 0)) tok.fail("frame time must be positive, found " + quoted(ft));
  if (!frame_time_in_range(h.frame_time))
    tok.fail("frame time " + quoted(ft) + " is outside " + kFrameTimeRange);
  h.frame_time_line = tok.line();
  // Values there would otherwise be skipped silently, shifting every frame.
  tok.expect_line_end("the frame time");
  return h;
}

Eigen::Quaternionf axis_rotation(Channel c, float degrees) {
  const float half = degrees * static_cast<float>(M_PI / 360.0);
  const float s = std::sin(half), w = std::cos(half);
  switch (c) {
    case Channel::x_rotation:
      return {w, s, 0, 0};
    case Channel::y_rotation:
      return {w, 0, s, 0};
    default:
      return {w, 0, 0, s};
  }
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// Parses the numbers of one frame line into `values` and returns how many the
// line holds; values beyond `values.size()` are counted, not parsed, so a
// too-long line reports its real length.
int parse_frame_values(std::string_view line, std::span<float> values, const std::string& path,
                       int line_number) {
  int count = 0;
  size_t p = 0;
  for (;;) {
    while (p < line.size() && is_blank(line[p])) ++p;
    if (p == line.size()) return count;
    const size_t start = p;
    while (p < line.size() && !is_blank(line[p])) ++p;
    if (count < static_cast<int>(values.size())) {
      const std::string_view token = line.substr(start, p - start);
      double v;
      if (const NumberError e = parse_number(token, v); e != NumberError::none)
        throw_import_error(path, line_number, number_problem(e, "value", token));
      values[count] = static_cast<float>(v);
    }
    ++count;
  }
}

// Applies one frame's channel values to the joints' offsets: position channels
// replace an offset component, rotations multiply in the listed order.
void store_frame(const std::vector<BvhJoint>& joints, const float* v, int frame, Clip& clip) {
  const size_t base = static_cast<size_t>(frame) * joints.size();
  for (size_t j = 0; j < joints.size(); ++j) {
    Eigen::Quaternionf q = Eigen::Quaternionf::Identity();
    Eigen::Vector3f t = joints[j].offset;
    for (Channel c : joints[j].channels) {
      const float x = *v++;
      if (c <= Channel::z_position)
        t[static_cast<int>(c)] = x;
      else
        q = q * axis_rotation(c, x);
    }
    clip.rotations[base + j] = q.normalized();
    clip.translations[base + j] = t;
  }
}

// Reads the frame lines (`text` starts on line `first_line`) into the clip; each
// line must hold `channel_count` numbers and there must be `header.frames` of them.
void parse_frames(std::string_view text, int first_line, const MotionHeader& header,
                  const std::string& path, const std::vector<BvhJoint>& joints, int channel_count,
                  Clip& clip) {
  std::vector<float> values(channel_count);
  int line = first_line;
  int last_filled_line = header.frame_time_line;  // where a truncated file ends
  int frame = 0;
  for (size_t pos = 0; pos < text.size(); ++line) {
    const size_t eol = std::min(text.find('\n', pos), text.size());
    const int count = parse_frame_values(text.substr(pos, eol - pos), values, path, line);
    pos = eol + 1;
    if (count == 0) continue;
    if (count != channel_count)
      throw_import_error(path, line,
                         "frame line has " + std::to_string(count) + " values, expected " +
                             std::to_string(channel_count));
    if (frame == header.frames)
      throw_import_error(path, line,
                         "more frame lines than 'Frames: " + std::to_string(header.frames) + "'");
    store_frame(joints, values.data(), frame++, clip);
    last_filled_line = line;
  }
  if (frame < header.frames)
    throw_import_error(path, last_filled_line,
                       "truncated: 'Frames: " + std::to_string(header.frames) + "' but " +
                           std::to_string(frame) + " frame lines");
}

// Frames to allocate: the header's count, but never more than the lines left,
// so a corrupt "Frames: 999999999" reports truncation instead of exhausting memory.
int frames_to_allocate(int header_frames, std::string_view frame_text) {
  const auto lines = std::count(frame_text.begin(), frame_text.end(), '\n') + 1;
  return static_cast<int>(std::min<std::ptrdiff_t>(header_frames, lines));
}

}  // namespace

Asset parse_bvh(std::string_view file_text, const std::string& path) {
  const std::string_view text = without_bom(file_text);
  // BVH is text: a NUL byte (a binary or padded file) is refused before
  // parsing, which would spend memory on it.
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw_import_error(path, int(std::count(text.begin(), text.begin() + nul, '\n')) + 1,
                       "a NUL byte: this is not a BVH text file");
  Tokenizer tok(text, path);
  const std::vector<BvhJoint> joints = parse_hierarchy(tok);
  const MotionHeader header = parse_motion_header(tok);
  const std::string_view frame_text = text.substr(tok.position());

  Clip clip;
  clip.name = path.substr(path.find_last_of('/') + 1);
  if (const size_t dot = clip.name.rfind('.'); dot != std::string::npos) clip.name.resize(dot);
  clip.frame_time = header.frame_time;
  int channel_count = 0;
  for (const BvhJoint& j : joints) {
    clip.skeleton.names.push_back(j.name);
    clip.skeleton.parents.push_back(j.parent);
    clip.skeleton.rest_offsets.push_back(j.offset);
    channel_count += static_cast<int>(j.channels.size());
  }
  // A header beyond the limits with fewer lines is reported as truncated below.
  const int frames = frames_to_allocate(header.frames, frame_text);
  if (frames > kMaxFrames || double(frames) * double(joints.size()) > kMaxClipSamples)
    tok.fail_at(header.frame_time_line,
                std::to_string(header.frames) + " frames of " + std::to_string(joints.size()) +
                    " joints: beyond the limits (1e7 frames, 5e7 joint poses per clip)");
  clip.allocate(frames, false);
  parse_frames(frame_text, tok.line(), header, path, joints, channel_count, clip);

  Asset asset;
  asset.path = path;
  asset.format = SourceFormat::bvh;
  asset.content_hash = content_hash(file_text.data(), file_text.size());
  asset.clips.push_back(std::move(clip));
  return asset;
}

Asset read_bvh(const std::string& path) {
  return parse_bvh(read_import_file(path), path);
}

}  // namespace penmime
