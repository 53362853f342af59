#include "io/asf_amc/amc_reader.h"

#include <climits>
#include <optional>
#include <filesystem>
#include <unordered_map>
#include <vector>

#include "core/clip.h"
#include "io/asf_amc/text_scan.h"
#include "io/file_bytes.h"

namespace footfall::io {
namespace {

using asf_amc_detail::equals_ignore_case;
using asf_amc_detail::is_blank_or_comment;
using asf_amc_detail::LineReader;
using asf_amc_detail::next_token;
using asf_amc_detail::NumberStatus;
using asf_amc_detail::Token;
using core::ErrorCode;

std::string shown(std::string_view text) {
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > 40) out += "...";
  return out + "'";
}

std::string quoted_path(const std::string& path) { return "'" + path + "'"; }

// A bone with values in each frame: where its values go in a frame row.
struct Slot {
  std::string_view name;
  int column = 0;
  int count = 0;
};

std::vector<std::string> asf_candidates(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const std::string stem = amc.stem().string();
  const fs::path dir = amc.parent_path();
  std::vector<std::string> out;
  const size_t cut = stem.find('_');
  if (cut != std::string::npos && cut > 0) out.push_back((dir / (stem.substr(0, cut) + ".asf")).string());
  out.push_back((dir / (stem + ".asf")).string());
  return out;
}

class AmcParser {
 public:
  AmcParser(std::string_view text, const std::string& path, const AsfSkeleton& skeleton)
      : text_(text), path_(path), skeleton_(skeleton) {}

  core::Result<core::RawClip> parse() {
    const core::RawClip& skel = skeleton_.skeleton_only;
    core::RawClip raw;
    raw.path = path_;
    raw.skeleton_path = skel.path;
    raw.format = core::SourceFormat::AsfAmc;
    raw.joints = skel.joints;
    raw.frame_time_s = kAmcDefaultFrameTimeS;
    raw.angle_unit = skeleton_.angle_unit;
    raw.stated_unit_m = skel.stated_unit_m;
    raw.stated_up = skel.stated_up;

    int column = 0;
    std::unordered_map<std::string_view, int> slot_of;
    std::unordered_map<std::string_view, int> no_dof;  // bones without values: name -> 1
    for (const core::RawJoint& rj : skel.joints) {
      const core::Joint& j = rj.joint;
      if (j.end_site) continue;
      if (j.channels.empty()) {
        no_dof.emplace(j.name, 1);
        continue;
      }
      slot_of.emplace(j.name, static_cast<int>(slots_.size()));
      slots_.push_back(Slot{j.name, column, static_cast<int>(j.channels.size())});
      column += static_cast<int>(j.channels.size());
    }
    raw.channels_per_frame = column;
    if (column == 0) {
      return core::make_error(ErrorCode::ChannelCount, path_, 0, 0,
                              "the skeleton " + quoted_path(skel.path) + " has no degrees of freedom");
    }
    const size_t cpf = static_cast<size_t>(column);
    // A frame needs at least two bytes per value, so this reserve is bounded by the text.
    raw.values.reserve(text_.size() / 8);

    std::vector<int> seen(slots_.size(), -1);  // frame index in which each slot was listed
    std::vector<int> previous_order, order;    // slots in the order the last frame listed them
    std::int64_t frames = 0;
    std::int64_t frame_number = 0;
    int frame_line = 0;
    int listed = 0;

    LineReader reader(text_);
    std::string_view line;
    while (reader.next(&line)) {
      const int ln = reader.line_number();
      if (is_blank_or_comment(line)) continue;
      size_t pos = 0;
      Token first;
      if (!next_token(line, &pos, &first)) continue;
      if (first.text[0] == ':') {
        if (frames > 0) {
          return error(ErrorCode::Syntax, ln, first.column,
                       "header keyword " + shown(first.text) + " after the first frame");
        }
        if (equals_ignore_case(first.text, ":DEGREES")) raw.angle_unit = core::AngleUnit::Degrees;
        if (equals_ignore_case(first.text, ":RADIANS")) raw.angle_unit = core::AngleUnit::Radians;
        continue;  // :FULLY-SPECIFIED and other header keywords carry nothing we use
      }
      std::int64_t number = 0;
      Token extra;
      size_t after = pos;
      if (asf_amc_detail::parse_int64(first.text, &number) && !next_token(line, &after, &extra)) {
        // A frame-number line: close the previous frame, open a new one.
        if (frames > 0) {
          if (auto e = check_complete(frame_line, frame_number, listed, seen, frames - 1); e) return *e;
        }
        if (number > INT_MAX || number < INT_MIN) {
          return error(ErrorCode::TooLarge, ln, first.column, "frame number " + shown(first.text) + " is too large");
        }
        if (frames > 0 && number != frame_number + 1) {
          return error(ErrorCode::FrameCount, ln, first.column,
                       "frame " + std::to_string(number) + " follows frame " + std::to_string(frame_number) +
                           "; frame numbers must be consecutive");
        }
        if (frames >= INT_MAX) return error(ErrorCode::TooLarge, ln, first.column, "too many frames");
        if (frames == 0) {
          raw.motion_line = ln;
          raw.frames_line = ln;
          raw.frames_column = first.column;
        }
        frame_number = number;
        frame_line = ln;
        raw.values.resize(raw.values.size() + cpf, 0.0);
        ++frames;
        std::swap(previous_order, order);
        order.clear();
        listed = 0;
        continue;
      }
      if (frames == 0) {
        return error(ErrorCode::Syntax, ln, first.column,
                     "expected a frame number before bone " + shown(first.text));
      }
      // Bone line. Files list bones in the same order every frame: try that first.
      int slot = -1;
      const size_t k = static_cast<size_t>(listed);
      if (k < previous_order.size() && slots_[static_cast<size_t>(previous_order[k])].name == first.text) {
        slot = previous_order[k];
      } else if (const auto it = slot_of.find(first.text); it != slot_of.end()) {
        slot = it->second;
      } else if (no_dof.count(first.text) != 0) {
        if (next_token(line, &after, &extra)) {
          return error(ErrorCode::ChannelCount, ln, extra.column,
                       "bone " + shown(first.text) + " has no dofs but the line holds values");
        }
        continue;
      } else {
        return error(ErrorCode::AmcUnknownBone, ln, first.column,
                     "bone " + shown(first.text) + " is not in the skeleton " + quoted_path(skel.path));
      }
      const int current = static_cast<int>(frames - 1);
      if (seen[static_cast<size_t>(slot)] == current) {
        return error(ErrorCode::AmcBoneCount, ln, first.column,
                     "frame " + std::to_string(frame_number) + " lists bone " + shown(first.text) + " twice");
      }
      seen[static_cast<size_t>(slot)] = current;
      order.push_back(slot);
      ++listed;
      const Slot& s = slots_[static_cast<size_t>(slot)];
      double* row = raw.values.data() + static_cast<size_t>(current) * cpf + static_cast<size_t>(s.column);
      Token value;
      for (int v = 0; v < s.count; ++v) {
        if (!next_token(line, &pos, &value)) {
          return error(ErrorCode::ChannelCount, ln, static_cast<int>(line.size()) + 1,
                       "bone " + shown(s.name) + " needs " + std::to_string(s.count) + " values, the line has " +
                           std::to_string(v));
        }
        const NumberStatus status = asf_amc_detail::parse_double(value.text, &row[v]);
        if (status == NumberStatus::Bad) {
          return error(ErrorCode::BadNumber, ln, value.column, "expected a number, found " + shown(value.text));
        }
        if (status == NumberStatus::NonFinite || !core::plausible_value(row[v])) {
          std::string what = "frame " + std::to_string(frames);
          if (frame_number != frames) what += " (numbered " + std::to_string(frame_number) + " in the file)";
          what += ", " + core::channel_label(raw.joints, s.column + v);
          return core::implausible_value(row[v], path_, ln, value.column, what, value.text);
        }
      }
      if (next_token(line, &pos, &value)) {
        return error(ErrorCode::ChannelCount, ln, value.column,
                     "bone " + shown(s.name) + " needs " + std::to_string(s.count) + " values, the line has more");
      }
    }
    if (frames == 0) {
      return error(ErrorCode::EmptyClip, reader.line_number(), reader.line_number() > 0 ? 1 : 0,
                   "the file holds no frames of motion");
    }
    if (auto e = check_complete(frame_line, frame_number, listed, seen, frames - 1); e) return *e;
    raw.declared_frames = frames;
    return raw;
  }

 private:
  core::Error error(ErrorCode code, int line, int column, std::string message) const {
    return core::make_error(code, path_, line, column, std::move(message));
  }

  std::optional<core::Error> check_complete(int frame_line, std::int64_t frame_number, int listed,
                                            const std::vector<int>& seen, std::int64_t frame) const {
    if (static_cast<size_t>(listed) == slots_.size()) return std::nullopt;
    std::string missing;
    for (size_t s = 0; s < slots_.size(); ++s) {
      if (seen[s] != static_cast<int>(frame)) {
        missing = std::string(slots_[s].name);
        break;
      }
    }
    return error(ErrorCode::AmcBoneCount, frame_line, 1,
                 "frame " + std::to_string(frame_number) + " lists " + std::to_string(listed) +
                     " bones, skeleton has " + std::to_string(slots_.size()) + " (missing " + shown(missing) + ")");
  }

  std::string_view text_;
  const std::string& path_;
  const AsfSkeleton& skeleton_;
  std::vector<Slot> slots_;
};

}  // namespace

core::Result<core::RawClip> parse_amc(std::string_view text, const std::string& path,
                                      const AsfSkeleton& skeleton) {
  try {
    AmcParser parser(text, path, skeleton);
    return parser.parse();
  } catch (const std::bad_alloc&) {
    return core::make_error(ErrorCode::TooLarge, path, 0, 0, "out of memory while reading the motion");
  }
}

std::string find_asf_for_amc(const std::string& amc_path) {
  std::error_code ec;
  for (const std::string& candidate : asf_candidates(amc_path)) {
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return "";
}

core::Result<core::RawClip> read_amc(const std::string& amc_path, const std::string& skeleton_path) {
  core::Result<std::string> bytes = read_file_bytes(amc_path);
  if (!bytes.ok()) return bytes.error();
  std::string asf_path = skeleton_path;
  std::error_code ec;
  if (!asf_path.empty()) {
    if (!std::filesystem::is_regular_file(asf_path, ec)) {
      return core::make_error(ErrorCode::SkeletonNotFound, amc_path, 0, 0,
                              "the skeleton " + quoted_path(asf_path) + " does not exist");
    }
  } else {
    asf_path = find_asf_for_amc(amc_path);
    if (asf_path.empty()) {
      std::string tried;
      for (const std::string& c : asf_candidates(amc_path)) tried += (tried.empty() ? "" : " and ") + quoted_path(c);
      return core::make_error(ErrorCode::SkeletonNotFound, amc_path, 0, 0,
                              "no ASF skeleton found: tried " + tried);
    }
  }
  core::Result<AsfSkeleton> skeleton = read_asf(asf_path);
  if (!skeleton.ok()) return skeleton.error();
  return parse_amc(*bytes, amc_path, *skeleton);
}

}  // namespace footfall::io
