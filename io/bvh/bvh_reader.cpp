#include "io/bvh/bvh_reader.h"

#include <cstdint>
#include <new>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/ascii.h"
#include "core/clip.h"
#include "io/bvh/bvh_number.h"
#include "io/file_bytes.h"

namespace footfall::io {
namespace {

using core::ChannelType;
using core::ErrorCode;

// Thrown inside the parser only, to unwind from deep in a helper; parse_bvh catches it.
struct ParseFailure {
  core::Error error;
};

constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
// Whitespace that does not end a line.
constexpr bool is_inline_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

using core::equals_ignore_case;

// A token shown in a message: at most 24 characters, control and non-ASCII bytes escaped.
std::string quote(std::string_view text) {
  std::string out = "'";
  const size_t n = text.size() < 24 ? text.size() : 24;
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > n) out += "...";
  out += "'";
  return out;
}

bool parse_channel_name(std::string_view text, ChannelType* out) {
  static constexpr std::pair<std::string_view, ChannelType> kNames[] = {
      {"Xposition", ChannelType::XPosition}, {"Yposition", ChannelType::YPosition},
      {"Zposition", ChannelType::ZPosition}, {"Xrotation", ChannelType::XRotation},
      {"Yrotation", ChannelType::YRotation}, {"Zrotation", ChannelType::ZRotation}};
  for (const auto& [name, type] : kNames) {
    if (equals_ignore_case(text, name)) {
      *out = type;
      return true;
    }
  }
  return false;
}

// Present rotation axes first in file order, then the missing ones in X, Y, Z order.
core::RotationOrder rotation_order_of(const std::vector<ChannelType>& channels) {
  core::RotationOrder order;
  bool present[3] = {false, false, false};
  size_t n = 0;
  for (ChannelType c : channels) {
    if (!core::is_rotation(c)) continue;
    const auto axis = core::channel_axis(c);
    present[static_cast<int>(axis)] = true;
    order.axes[n++] = axis;
  }
  if (n == 0) return core::RotationOrder{};
  for (int a = 0; a < 3 && n < 3; ++a) {
    if (!present[a]) order.axes[n++] = static_cast<core::Axis>(a);
  }
  return order;
}

struct Token {
  std::string_view text;  // empty at the end of the input
  int line = 0;
  int column = 0;
};

struct OpenBlock {
  int joint = 0;
  bool has_offset = false;
  bool has_channels = false;
  int end_sites = 0;  // end sites seen so far among its children (for unique names)
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& path)
      : p_(text.data()), end_(text.data() + text.size()),
        line_start_(text.data()), path_(path) {}

  core::RawClip parse() {
    core::RawClip raw;
    raw.path = path_;
    raw.skeleton_path = path_;
    raw.format = core::SourceFormat::Bvh;
    raw.angle_unit = core::AngleUnit::Degrees;
    if (end_ - p_ >= 3 && static_cast<unsigned char>(p_[0]) == 0xEF &&
        static_cast<unsigned char>(p_[1]) == 0xBB && static_cast<unsigned char>(p_[2]) == 0xBF) {
      p_ += 3;
      line_start_ = p_;
    }
    parse_hierarchy(&raw);
    parse_motion(&raw);
    return raw;
  }

 private:
  [[noreturn]] void fail(ErrorCode code, int line, int column, std::string message) const {
    throw ParseFailure{core::make_error(code, path_, line, column, std::move(message))};
  }
  [[noreturn]] void fail_at(ErrorCode code, const char* at, std::string message) const {
    fail(code, line_, column_of(at), std::move(message));
  }
  [[noreturn]] void fail_at(ErrorCode code, const Token& t, std::string message) const {
    fail(code, t.line, t.column, std::move(message));
  }
  int column_of(const char* at) const { return static_cast<int>(at - line_start_) + 1; }

  void skip_space() {
    while (p_ < end_ && is_space(*p_)) {
      if (*p_ == '\n') {
        ++line_;
        line_start_ = p_ + 1;
      }
      ++p_;
    }
  }

  // Words end at whitespace or a brace; a brace is a token of its own.
  Token next_token() {
    skip_space();
    Token t;
    t.line = line_;
    t.column = column_of(p_);
    const char* start = p_;
    if (p_ == end_) return t;
    if (*p_ == '{' || *p_ == '}') {
      ++p_;
    } else {
      while (p_ < end_ && !is_space(*p_) && *p_ != '{' && *p_ != '}') ++p_;
    }
    t.text = std::string_view(start, static_cast<size_t>(p_ - start));
    return t;
  }

  Token peek_token() {
    const char* p = p_;
    const char* ls = line_start_;
    const int line = line_;
    Token t = next_token();
    p_ = p;
    line_start_ = ls;
    line_ = line;
    return t;
  }

  static bool is_keyword(std::string_view t) {
    return t == "{" || t == "}" || equals_ignore_case(t, "ROOT") || equals_ignore_case(t, "JOINT") || equals_ignore_case(t, "End") ||
           equals_ignore_case(t, "OFFSET") || equals_ignore_case(t, "CHANNELS") || equals_ignore_case(t, "MOTION");
  }

  // Rest of the current line up to a brace, trimmed: joint names may hold spaces.
  std::string_view read_name() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n' && *p_ != '{' && *p_ != '}') ++p_;
    const char* stop = p_;
    while (stop > start && is_inline_space(stop[-1])) --stop;
    return std::string_view(start, static_cast<size_t>(stop - start));
  }

  void expect_open_brace(std::string_view what) {
    const Token t = next_token();
    if (t.text == "{") return;
    if (t.text.empty()) fail_at(ErrorCode::UnexpectedEnd, t, "the file ends where '{' should open " + std::string(what));
    fail_at(ErrorCode::Syntax, t, "expected '{' to open " + std::string(what) + ", found " + quote(t.text));
  }

  // One OFFSET component of joint; finite and within core::kMaxAbsValue.
  double read_offset_component(const core::Joint& joint) {
    const Token t = next_token();
    if (t.text.empty()) fail_at(ErrorCode::UnexpectedEnd, t, "the file ends where an OFFSET component should be");
    const char* p = t.text.data();
    const char* stop = p + t.text.size();
    double value = 0.0;
    if (detail::scan_bvh_number(&p, stop, &value) != detail::NumberScan::Ok || p != stop) {
      fail_at(ErrorCode::BadNumber, t, "expected an OFFSET component, found " + quote(t.text));
    }
    if (!core::plausible_value(value)) {
      throw ParseFailure{core::implausible_value(value, path_, t.line, t.column,
                                                 "an OFFSET component of joint " + quote(joint.name), t.text)};
    }
    return value;
  }

  void parse_hierarchy(core::RawClip* raw) {
    const Token head = next_token();
    if (head.text.empty()) fail_at(ErrorCode::UnexpectedEnd, head, "the file is empty; expected HIERARCHY");
    if (!equals_ignore_case(head.text, "HIERARCHY")) {
      fail_at(ErrorCode::Syntax, head, "expected HIERARCHY, found " + quote(head.text));
    }
    std::vector<OpenBlock> open;
    std::unordered_set<std::string_view> names;
    bool root_seen = false;
    for (;;) {
      const Token t = next_token();
      if (t.text.empty()) {
        if (!open.empty()) {
          fail_at(ErrorCode::Hierarchy, t, "the file ends with " + std::to_string(open.size()) +
                                               " block(s) still open: '}' missing");
        }
        if (!root_seen) fail_at(ErrorCode::Hierarchy, t, "the hierarchy defines no joints");
        fail_at(ErrorCode::UnexpectedEnd, t, "the file ends where MOTION should follow the hierarchy");
      }
      const bool is_root = equals_ignore_case(t.text, "ROOT");
      if (is_root || equals_ignore_case(t.text, "JOINT")) {
        if (is_root && root_seen) fail_at(ErrorCode::Hierarchy, t, "a second ROOT; only one skeleton per file is supported");
        if (is_root && !open.empty()) fail_at(ErrorCode::Hierarchy, t, "ROOT inside a joint block");
        if (!is_root && open.empty()) {
          fail_at(ErrorCode::Hierarchy, t, root_seen ? "JOINT outside the ROOT block" : "JOINT before ROOT");
        }
        if (!is_root && raw->joints[static_cast<size_t>(open.back().joint)].joint.end_site) {
          fail_at(ErrorCode::Hierarchy, t, "an End Site cannot have child joints");
        }
        const std::string_view name = read_name();
        if (name.empty()) fail(ErrorCode::Syntax, line_, column_of(p_), "expected a joint name");
        add_joint(raw, &open, t, name, /*end_site=*/false);
        if (!names.insert(name).second) fail_at(ErrorCode::Hierarchy, t, "duplicate joint name " + quote(name));
        root_seen = true;
        expect_open_brace("the joint's block");
      } else if (equals_ignore_case(t.text, "End")) {
        const Token site = next_token();
        if (site.text.empty()) fail_at(ErrorCode::UnexpectedEnd, site, "the file ends after 'End'; expected 'Site'");
        if (!equals_ignore_case(site.text, "Site")) fail_at(ErrorCode::Syntax, site, "expected 'Site' after 'End', found " + quote(site.text));
        if (open.empty()) fail_at(ErrorCode::Hierarchy, t, "End Site outside any joint block");
        OpenBlock& parent_block = open.back();
        const core::Joint& parent = raw->joints[static_cast<size_t>(parent_block.joint)].joint;
        if (parent.end_site) fail_at(ErrorCode::Hierarchy, t, "an End Site cannot hold another End Site");
        std::string name = parent.name + "_End";
        if (++parent_block.end_sites > 1) name += std::to_string(parent_block.end_sites);
        add_joint(raw, &open, t, name, /*end_site=*/true);
        expect_open_brace("the End Site's block");
      } else if (t.text == "}") {
        if (open.empty()) fail_at(ErrorCode::Hierarchy, t, "'}' without a matching '{'");
        const OpenBlock& b = open.back();
        const core::RawJoint& rj = raw->joints[static_cast<size_t>(b.joint)];
        if (!b.has_offset) fail_at(ErrorCode::Syntax, t, "the block of " + quote(rj.joint.name) + " has no OFFSET");
        if (!b.has_channels && !rj.joint.end_site) {
          fail_at(ErrorCode::Syntax, t, "the block of " + quote(rj.joint.name) + " has no CHANNELS");
        }
        open.pop_back();
      } else if (t.text == "{") {
        fail_at(ErrorCode::Hierarchy, t, "'{' that opens no joint");
      } else if (equals_ignore_case(t.text, "OFFSET")) {
        if (open.empty()) fail_at(ErrorCode::Syntax, t, "OFFSET outside any joint block");
        if (open.back().has_offset) fail_at(ErrorCode::Syntax, t, "a second OFFSET in one block");
        open.back().has_offset = true;
        core::Joint& j = raw->joints[static_cast<size_t>(open.back().joint)].joint;
        for (int k = 0; k < 3; ++k) j.offset[k] = read_offset_component(j);
      } else if (equals_ignore_case(t.text, "CHANNELS")) {
        if (open.empty()) fail_at(ErrorCode::Syntax, t, "CHANNELS outside any joint block");
        OpenBlock& b = open.back();
        core::RawJoint& rj = raw->joints[static_cast<size_t>(b.joint)];
        if (rj.joint.end_site) fail_at(ErrorCode::ChannelCount, t, "an End Site cannot have CHANNELS");
        if (b.has_channels) fail_at(ErrorCode::Syntax, t, "a second CHANNELS in one block");
        b.has_channels = true;
        read_channels(&rj.joint);
        raw->channels_per_frame += static_cast<int>(rj.joint.channels.size());
      } else if (equals_ignore_case(t.text, "MOTION")) {
        if (!root_seen) fail_at(ErrorCode::Hierarchy, t, "the hierarchy defines no joints");
        if (!open.empty()) {
          fail_at(ErrorCode::Hierarchy, t, "MOTION with " + std::to_string(open.size()) +
                                               " block(s) still open: '}' missing");
        }
        motion_token_ = t;
        return;
      } else {
        fail_at(ErrorCode::Syntax, t, "unexpected " + quote(t.text) + " in the hierarchy");
      }
    }
  }

  void add_joint(core::RawClip* raw, std::vector<OpenBlock>* open, const Token& t, std::string_view name,
                 bool end_site) {
    if (static_cast<int>(open->size()) > kMaxBvhDepth) {
      fail_at(ErrorCode::TooDeep, t, "the hierarchy nests deeper than " + std::to_string(kMaxBvhDepth) + " levels");
    }
    if (raw->joints.size() >= static_cast<size_t>(kMaxBvhJoints)) {
      fail_at(ErrorCode::TooLarge, t, "more than " + std::to_string(kMaxBvhJoints) + " joints");
    }
    core::RawJoint rj;
    rj.joint.name = std::string(name);
    rj.joint.parent = open->empty() ? -1 : open->back().joint;
    rj.joint.end_site = end_site;
    rj.line = t.line;
    raw->joints.push_back(std::move(rj));
    open->push_back(OpenBlock{static_cast<int>(raw->joints.size()) - 1, false, false, 0});
  }

  void read_channels(core::Joint* joint) {
    const Token count_token = next_token();
    if (count_token.text.empty()) fail_at(ErrorCode::UnexpectedEnd, count_token, "the file ends where the channel count should be");
    int count = -1;
    if (count_token.text.size() == 1 && count_token.text[0] >= '0' && count_token.text[0] <= '6') {
      count = count_token.text[0] - '0';
    }
    if (count < 0) {
      fail_at(ErrorCode::ChannelCount, count_token, "expected a channel count from 0 to 6, found " + quote(count_token.text));
    }
    bool seen[6] = {false, false, false, false, false, false};
    for (int i = 0; i < count; ++i) {
      const Token t = next_token();
      if (t.text.empty()) fail_at(ErrorCode::UnexpectedEnd, t, "the file ends inside a CHANNELS list");
      ChannelType type{};
      if (!parse_channel_name(t.text, &type)) {
        double ignored = 0.0;
        const char* p = t.text.data();
        const bool number = detail::scan_bvh_number(&p, t.text.data() + t.text.size(), &ignored) ==
                            detail::NumberScan::Ok;
        if (is_keyword(t.text) || number) {
          fail_at(ErrorCode::ChannelCount, t, "CHANNELS " + std::to_string(count) + " lists only " +
                                                  std::to_string(i) + " channel name(s)");
        }
        fail_at(ErrorCode::UnknownChannel, t, "unknown channel " + quote(t.text) +
                                                  "; expected Xposition ... Zrotation");
      }
      if (seen[static_cast<int>(type)]) fail_at(ErrorCode::ChannelCount, t, "channel " + quote(t.text) + " listed twice");
      seen[static_cast<int>(type)] = true;
      joint->channels.push_back(type);
    }
    const Token after = peek_token();
    ChannelType extra{};
    if (parse_channel_name(after.text, &extra)) {
      fail_at(ErrorCode::ChannelCount, after, "CHANNELS " + std::to_string(count) + " lists more channel names");
    }
    joint->rotation_order = rotation_order_of(joint->channels);
  }

  // Matches a keyword at p_ ignoring case; does not consume on failure.
  bool match_word(std::string_view word) {
    if (static_cast<size_t>(end_ - p_) < word.size()) return false;
    if (!equals_ignore_case(std::string_view(p_, word.size()), word)) return false;
    p_ += word.size();
    return true;
  }

  void skip_colon() {
    skip_space();
    if (p_ < end_ && *p_ == ':') ++p_;
    skip_space();
  }

  void parse_motion(core::RawClip* raw) {
    // "Frames:" with any spacing, then the count.
    skip_space();
    if (p_ == end_) fail_at(ErrorCode::UnexpectedEnd, p_, "the file ends where 'Frames:' should be");
    if (!match_word("Frames")) fail_at(ErrorCode::Syntax, p_, "expected 'Frames:' after MOTION");
    skip_colon();
    const std::int64_t frames = read_frame_count();
    skip_space();
    if (p_ == end_) fail_at(ErrorCode::UnexpectedEnd, p_, "the file ends where 'Frame Time:' should be");
    const int frame_word_line = line_;
    const int frame_word_column = column_of(p_);
    if (!match_word("Frame")) fail_at(ErrorCode::Syntax, p_, "expected 'Frame Time:'");
    skip_space();
    if (!match_word("Time")) fail(ErrorCode::Syntax, frame_word_line, frame_word_column, "expected 'Frame Time:'");
    skip_colon();
    read_frame_time(raw);
    raw->declared_frames = frames;
    raw->frames_line = frames_line_;
    raw->frames_column = frames_column_;
    raw->motion_line = line_ + 1;

    const int channels = raw->channels_per_frame;
    if (channels == 0) {
      fail(ErrorCode::ChannelCount, motion_token_.line, motion_token_.column,
           "the hierarchy declares no channels, so there is no motion to read");
    }
    // Every value needs at least two bytes (a digit and the separator before it), so a
    // count the remaining bytes cannot hold is rejected before anything is allocated.
    const auto bytes_left = static_cast<std::uint64_t>(end_ - p_);
    if (static_cast<std::uint64_t>(frames) > bytes_left / (2 * static_cast<std::uint64_t>(channels))) {
      fail(ErrorCode::FrameCount, frames_line_, frames_column_,
           "the header declares " + std::to_string(frames) + " frames of " + std::to_string(channels) +
               " values, more than the remaining " + std::to_string(bytes_left) + " bytes can hold");
    }
    read_values(raw, frames, channels);
  }

  std::int64_t read_frame_count() {
    frames_line_ = line_;
    frames_column_ = column_of(p_);
    if (p_ == end_) fail_at(ErrorCode::UnexpectedEnd, p_, "the file ends where the frame count should be");
    const char* start = p_;
    bool negative = false;
    if (*p_ == '-' || *p_ == '+') {
      negative = *p_ == '-';
      ++p_;
    }
    std::int64_t value = 0;
    int digits = 0;
    while (p_ < end_ && *p_ >= '0' && *p_ <= '9') {
      if (digits < 18) value = value * 10 + (*p_ - '0');
      ++digits;
      ++p_;
    }
    if (digits == 0 || (p_ < end_ && !is_space(*p_))) {
      while (p_ < end_ && !is_space(*p_)) ++p_;
      fail(ErrorCode::FrameCount, frames_line_, frames_column_,
           "expected a whole number of frames, found " +
               quote(std::string_view(start, static_cast<size_t>(p_ - start))));
    }
    if (negative && value > 0) fail(ErrorCode::FrameCount, frames_line_, frames_column_, "the frame count is negative");
    if (digits > 10 || value > INT32_MAX) {
      fail(ErrorCode::FrameCount, frames_line_, frames_column_,
           "the frame count " + quote(std::string_view(start, static_cast<size_t>(p_ - start))) +
               " is larger than 2147483647");
    }
    return value;
  }

  void read_frame_time(core::RawClip* raw) {
    raw->frame_time_line = line_;
    const char* start = p_;
    if (p_ == end_) fail_at(ErrorCode::UnexpectedEnd, p_, "the file ends where the frame time should be");
    double value = 0.0;
    const char* q = p_;
    if (detail::scan_bvh_number(&q, end_, &value) != detail::NumberScan::Ok || (q < end_ && !is_space(*q))) {
      const char* stop = p_;
      while (stop < end_ && !is_space(*stop)) ++stop;
      fail_at(ErrorCode::BadNumber, start, "expected the frame time in seconds, found " +
                                               quote(std::string_view(start, static_cast<size_t>(stop - start))));
    }
    if (!core::plausible_frame_time(value)) {
      fail_at(ErrorCode::FrameTime, start,
              "the frame time must be between 1e-06 and 1e+06 seconds (1e6 to 1e-6 frames per second)");
    }
    p_ = q;
    raw->frame_time_s = value;
  }

  // The hot loop: one frame per line, values separated by spaces or tabs. Lines are
  // counted once per frame, not per character.
  void read_values(core::RawClip* raw, std::int64_t frames, int channels) {
    std::vector<double>& values = raw->values;
    values.reserve(static_cast<size_t>(frames) * static_cast<size_t>(channels));
    const char* p = p_;
    const char* const end = end_;
    for (std::int64_t f = 0; f < frames; ++f) {
      while (p < end && is_space(*p)) {
        if (*p == '\n') {
          ++line_;
          line_start_ = p + 1;
        }
        ++p;
      }
      if (p == end) {
        p_ = p;
        fail_at(ErrorCode::FrameCount, p, "the file ends after " + std::to_string(f) + " of the " +
                                              std::to_string(frames) + " declared frames");
      }
      if (f == 0) raw->motion_line = line_;
      for (int c = 0; c < channels; ++c) {
        if (c > 0) {
          while (p < end && is_inline_space(*p)) ++p;
          if (p == end) {
            fail_at(ErrorCode::FrameCount, p, "the file ends inside frame " + std::to_string(f + 1) + " after " +
                                                  std::to_string(c) + " of " + std::to_string(channels) + " values");
          }
          if (*p == '\n') {
            fail_at(ErrorCode::ChannelCount, p, "frame " + std::to_string(f + 1) + " holds " + std::to_string(c) +
                                                    " values; the hierarchy declares " + std::to_string(channels) +
                                                    " channels");
          }
        }
        const char* number = p;
        double v = 0.0;
        if (detail::scan_bvh_number(&p, end, &v) != detail::NumberScan::Ok || (p < end && !is_space(*p))) {
          const char* stop = number;
          while (stop < end && !is_space(*stop)) ++stop;
          fail_at(ErrorCode::BadNumber, number,
                  "expected a number, found " + quote(std::string_view(number, static_cast<size_t>(stop - number))));
        }
        if (!core::plausible_value(v)) [[unlikely]] {
          const std::string_view text(number, static_cast<size_t>(p - number));
          throw ParseFailure{core::implausible_value(
              v, path_, line_, column_of(number),
              "frame " + std::to_string(f + 1) + ", " + core::channel_label(raw->joints, c), text)};
        }
        values.push_back(v);
      }
      while (p < end && is_inline_space(*p)) ++p;
      if (p < end && *p != '\n') {
        fail_at(ErrorCode::ChannelCount, p, "frame " + std::to_string(f + 1) + " holds more than the " +
                                                std::to_string(channels) + " values the hierarchy declares");
      }
    }
    p_ = p;
    skip_space();
    if (p_ != end_) {
      fail_at(ErrorCode::FrameCount, p_, "the data continues after the " + std::to_string(frames) + " declared frames");
    }
  }

  const char* p_;
  const char* end_;
  const char* line_start_;
  int line_ = 1;
  const std::string& path_;
  Token motion_token_;
  int frames_line_ = 0;
  int frames_column_ = 0;
};

}  // namespace

core::Result<core::RawClip> parse_bvh(std::string_view text, const std::string& path) {
  // Lines and columns are ints.
  if (text.size() > static_cast<size_t>(INT32_MAX)) {
    return core::make_error(ErrorCode::TooLarge, path, 0, 0, "BVH text over 2 GiB is not supported");
  }
  try {
    Parser parser(text, path);
    return parser.parse();
  } catch (const ParseFailure& failure) {
    return failure.error;
  } catch (const std::bad_alloc&) {
    return core::make_error(ErrorCode::TooLarge, path, 0, 0, "the file needs more memory than is available");
  }
}

core::Result<core::RawClip> read_bvh(const std::string& path) {
  core::Result<std::string> bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_bvh(*bytes, path);
}

}  // namespace footfall::io
