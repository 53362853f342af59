// BVH writer: a skeleton and per-frame channel values -> BVH text.
//
// The hierarchy is written depth-first from the root (ROOT, JOINT, End Site), each
// joint with its OFFSET and its channels in the joint's own order, then MOTION, Frames
// and Frame Time. Every number is written in std::to_chars shortest round-trip form, so
// io::parse_bvh reads back bit-identical values. Joint names are written as they are;
// end sites are written as "End Site" (their names are not stored in BVH).
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace footfall::io {

struct BvhWriteOptions {
  std::string indent = "\t";       // one nesting level
  std::string line_ending = "\n";  // "\n" or "\r\n"
};

// Writes skeleton and channels. channels holds num_frames x skeleton.num_channels()
// values, frame-major, each frame's values in joint index order and each joint's in its
// channel order (exactly RawClip::values); angles in degrees, lengths in skeleton units.
// Joints may be in any parents-first order: values are re-ordered to the depth-first
// order the file needs. Preconditions (asserted): skeleton has exactly one root, at
// index 0, parents precede children, end sites have no channels and no children,
// channels.size() == num_frames * skeleton.num_channels(), frame_time_s > 0. Non-finite
// values are written as to_chars spells them, and a reader will reject them.
// The values are written as given, so a file re-written this way keeps its translation
// convention (and its ambiguity). axis_rotation is not written (BVH has none): use the
// Motion overload, which writes for every reader.
std::string format_bvh(const core::Skeleton& skeleton, const std::vector<double>& channels,
                       int num_frames, double frame_time_s, const BvhWriteOptions& options = {});

// Writes a Motion on bvh_compatible_skeleton(skeleton): rotation channels hold Euler
// angles in each joint's rotation order, continuous over frames; translation channels
// hold the joint's full local translation (the root's: its position), the convention
// assimp, Blender and the BVH specification read, whatever convention the source file
// used. OFFSETs are the skeleton's, except that when Footfall's reader would take the
// translation channels as added to the OFFSET (core::detect_translation_convention says
// AddToOffset, e.g. a moving root with a non-zero OFFSET and no other translated joint),
// the OFFSET is written as 0 on every axis that has a translation channel, where adding
// and replacing agree. So every reader, and read_bvh + build_clip with the Auto
// convention, gives the motion's joint positions. See docs/formats.md.
// Precondition: motion.num_joints == skeleton.num_joints(); joints without translation
// channels other than the root have translation == offset in every frame (core::Motion).
std::string format_bvh(const core::Skeleton& skeleton, const core::Motion& motion,
                       const BvhWriteOptions& options = {});

// The skeleton as BVH can state it, and as every reader reads it: axis_rotation set to
// identity; every joint with rotation channels gets all three, in its rotation order (a
// rotation about an ASF bone's tilted axis, or one a solver gave a hinge joint, needs all
// three BVH angles); the root and every joint with a translation channel get all three
// translation channels (existing ones keep their order when all three are there) and all
// three rotation channels, because assimp reads translation channels only on a joint with
// six. Joints without channels keep none.
core::Skeleton bvh_compatible_skeleton(const core::Skeleton& skeleton);

// Writes bvh_text to path atomically (io::write_file_atomic). Errors: Io.
core::Status write_bvh_file(const std::string& path, const std::string& bvh_text);

}  // namespace footfall::io
