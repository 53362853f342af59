// RawClip: exactly what a motion file said, before any validation or conversion.
//
// Readers (io/) produce a RawClip; core::build_clip() checks it and turns it into a Clip.
// Values stay as written: lengths in file units, angles in the file's angle unit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/schema.h"
#include "core/skeleton.h"

namespace footfall::core {

enum class SourceFormat { Bvh, AsfAmc };
enum class AngleUnit { Degrees, Radians };
enum class UpAxis { Y, Z, NegY, NegZ, X, NegX };

// Spellings (configs, --up): bvh | asf-amc; y z -y -z x -x.
inline constexpr EnumName<SourceFormat> kSourceFormatNames[] = {{SourceFormat::Bvh, "bvh"},
                                                                {SourceFormat::AsfAmc, "asf-amc"}};
inline constexpr EnumName<UpAxis> kUpAxisNames[] = {{UpAxis::Y, "y"},     {UpAxis::Z, "z"},
                                                    {UpAxis::NegY, "-y"}, {UpAxis::NegZ, "-z"},
                                                    {UpAxis::X, "x"},     {UpAxis::NegX, "-x"}};

struct RawJoint {
  Joint joint;        // name, parent, offset (file units), channels, orders, axis, end_site
  int line = 0;       // 1-based line of the joint's declaration in its file
};

struct RawClip {
  std::string path;                   // the motion file, as the user gave it
  std::string skeleton_path;          // the skeleton file (same as path for BVH)
  SourceFormat format = SourceFormat::Bvh;
  std::vector<RawJoint> joints;       // parents first
  std::int64_t declared_frames = 0;   // as the header says (BVH "Frames:", AMC: counted)
  int frames_line = 0;                // where the frame count is written (BVH: the number after
  int frames_column = 0;              // "Frames:"; AMC: the first frame number), 0 = unknown
  double frame_time_s = 0.0;          // as the header says (AMC: 0 = not stated)
  int frame_time_line = 0;
  int motion_line = 0;                // line of the first frame's values
  int channels_per_frame = 0;         // sum of the joints' channel counts
  std::vector<double> values;         // frames x channels_per_frame, file order
  AngleUnit angle_unit = AngleUnit::Degrees;
  std::optional<double> stated_unit_m;  // metres per file length unit, where the file states it
  std::optional<UpAxis> stated_up;      // up axis, where the file states it

  std::int64_t num_frames() const {
    return channels_per_frame > 0 ? static_cast<std::int64_t>(values.size()) / channels_per_frame : 0;
  }
};

}  // namespace footfall::core
