#include "io/bvh/bvh_writer.h"

#include <string>
#include <vector>

#include "core/clip.h"
#include "core/kinematics.h"
#include "io/bvh/bvh_reader.h"
#include "io/file_bytes.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

using core::ChannelType;

core::Skeleton skeleton_of(const core::RawClip& raw) {
  core::Skeleton s;
  for (const core::RawJoint& rj : raw.joints) s.joints.push_back(rj.joint);
  return s;
}

core::RawClip read_fixture(const std::string& name) {
  auto raw = read_bvh((test::source_dir() / "tests" / "data" / "bvh" / name).string());
  EXPECT_TRUE(raw.ok()) << (raw.ok() ? "" : core::format_error(raw.error()));
  return raw.ok() ? std::move(raw).value() : core::RawClip{};
}

TEST(BvhWriter, WritesTheHierarchyAndMotionInBvhLayout) {
  const core::RawClip raw = read_fixture("good/three_joints.bvh");
  const std::string text = format_bvh(skeleton_of(raw), raw.values, 2, raw.frame_time_s);
  const std::string expected =
      "HIERARCHY\n"
      "ROOT Hips\n{\n"
      "\tOFFSET 0 0 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
      "\tJOINT Spine\n\t{\n"
      "\t\tOFFSET 0 5 0\n"
      "\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
      "\t\tJOINT Head\n\t\t{\n"
      "\t\t\tOFFSET 0 3 0.5\n"
      "\t\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n"
      "\t\t\t\tOFFSET 0 2 0\n"
      "\t\t\t}\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
      "1 10 -2 0 0 0 0 0 0 0 0 0\n"
      "1.5 10.25 -2.5 90 -45.5 12 0.5 -0.25 3 10 20 30\n";
  EXPECT_EQ(text, expected);
}

TEST(BvhWriter, HonoursIndentAndLineEnding) {
  const core::RawClip raw = read_fixture("good/three_joints.bvh");
  BvhWriteOptions options;
  options.indent = "  ";
  options.line_ending = "\r\n";
  const std::string text = format_bvh(skeleton_of(raw), raw.values, 2, raw.frame_time_s, options);
  EXPECT_NE(text.find("ROOT Hips\r\n{\r\n  OFFSET 0 0 0\r\n"), std::string::npos);
  EXPECT_EQ(text.find('\t'), std::string::npos);
  auto again = parse_bvh(text, "crlf.bvh");
  ASSERT_TRUE(again.ok()) << core::format_error(again.error());
  EXPECT_EQ(again->values, raw.values);
}

TEST(BvhWriter, ReordersValuesForSkeletonsThatAreNotDepthFirst) {
  // Breadth-first order: root, A, B, then A's child: the file needs root, A, A1, B.
  core::Skeleton s;
  auto joint = [](const char* name, int parent, std::vector<ChannelType> channels) {
    core::Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = Eigen::Vector3d(0, parent + 1.0, 0);
    j.channels = std::move(channels);
    return j;
  };
  s.joints = {joint("root", -1, {ChannelType::XPosition}), joint("A", 0, {ChannelType::XRotation}),
              joint("B", 0, {ChannelType::YRotation}), joint("A1", 1, {ChannelType::ZRotation})};
  const std::vector<double> values = {1, 2, 3, 4};  // root, A, B, A1
  auto raw = parse_bvh(format_bvh(s, values, 1, 0.5), "bfs.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  ASSERT_EQ(raw->joints.size(), 4u);
  EXPECT_EQ(raw->joints[2].joint.name, "A1");
  EXPECT_EQ(raw->joints[3].joint.name, "B");
  EXPECT_EQ(raw->values, (std::vector<double>{1, 2, 4, 3}));
}

TEST(BvhWriter, GivesTiltedAsfJointsAllThreeRotationChannels) {
  core::Skeleton s;
  core::Joint root;
  root.name = "root";
  root.channels = {ChannelType::XPosition, ChannelType::YPosition, ChannelType::ZPosition,
                   ChannelType::XRotation, ChannelType::YRotation, ChannelType::ZRotation};
  core::RotationOrder::parse("XYZ", &root.rotation_order);
  core::Joint knee;
  knee.name = "knee";
  knee.parent = 0;
  knee.offset = Eigen::Vector3d(0, -4, 0);
  knee.channels = {ChannelType::XRotation};
  core::RotationOrder::parse("XYZ", &knee.rotation_order);
  knee.axis_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 0, 1)));
  core::Joint end;
  end.name = "knee_End";
  end.parent = 1;
  end.offset = Eigen::Vector3d(0, -4, 0);
  end.end_site = true;
  s.joints = {root, knee, end};

  const core::Skeleton bvh = bvh_compatible_skeleton(s);
  EXPECT_EQ(bvh.joints[0].channels, root.channels);
  EXPECT_EQ(bvh.joints[1].channels,
            (std::vector<ChannelType>{ChannelType::XRotation, ChannelType::YRotation, ChannelType::ZRotation}));
  EXPECT_TRUE(bvh.joints[1].axis_rotation.isApprox(Eigen::Quaterniond::Identity()));

  // A knee bend about the tilted axis survives the trip through BVH.
  core::Motion m;
  m.resize(1, 3);
  m.frame_time_s = 0.01;
  m.translation(0, 0) = Eigen::Vector3d(1, 2, 3);
  m.translation(0, 1) = knee.offset;
  m.translation(0, 2) = end.offset;
  m.rotation(0, 1) = knee.axis_rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX())) *
                     knee.axis_rotation.conjugate();
  auto raw = parse_bvh(format_bvh(s, m), "asf.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  auto clip = core::build_clip(*raw, {core::TranslationConvention::AddToOffset, {}});
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  const core::GlobalPoses want = core::forward_kinematics(s, m);
  const core::GlobalPoses got = core::forward_kinematics(clip->skeleton, clip->motion);
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(test::vectors_near(got.position(0, j), want.position(0, j), 1e-12)) << j;
}

// A joint of a hand-built skeleton; an end site when channels is empty and end_site.
core::Joint make_joint(const char* name, int parent, const Eigen::Vector3d& offset, std::vector<ChannelType> channels,
                       const char* rotation_order = "ZYX", bool end_site = false) {
  core::Joint j;
  j.name = name;
  j.parent = parent;
  j.offset = offset;
  j.channels = std::move(channels);
  EXPECT_TRUE(core::RotationOrder::parse(rotation_order, &j.rotation_order));
  j.end_site = end_site;
  return j;
}

// The joint of a written file with this name.
const core::Joint& written_joint(const core::RawClip& raw, const std::string& name) {
  for (const core::RawJoint& rj : raw.joints) {
    if (rj.joint.name == name) return rj.joint;
  }
  ADD_FAILURE() << "no joint " << name;
  return raw.joints.front().joint;
}

// The first value of joint's channel c in frame f of raw.
double channel_value(const core::RawClip& raw, int f, const std::string& name, ChannelType c) {
  int column = 0;
  for (const core::RawJoint& rj : raw.joints) {
    for (ChannelType k : rj.joint.channels) {
      if (rj.joint.name == name && k == c) {
        return raw.values[static_cast<size_t>(f) * static_cast<size_t>(raw.channels_per_frame) +
                          static_cast<size_t>(column)];
      }
      ++column;
    }
  }
  ADD_FAILURE() << "no channel on " << name;
  return 0.0;
}

void expect_same_positions(const core::Skeleton& s, const core::Motion& m, const std::string& text, double tol) {
  auto raw = parse_bvh(text, "written.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  auto clip = core::build_clip(*raw);  // Auto, as every command reads
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  const core::GlobalPoses want = core::forward_kinematics(s, m);
  const core::GlobalPoses got = core::forward_kinematics(clip->skeleton, clip->motion);
  ASSERT_EQ(got.positions.size(), want.positions.size());
  for (size_t k = 0; k < want.positions.size(); ++k) {
    ASSERT_TRUE(test::vectors_near(got.positions[k], want.positions[k], tol)) << k;
  }
}

// Translation keyed on every joint, replacing the OFFSET (Bandai Namco's layout): the
// channels are written as the full local translation, as assimp and Blender read them,
// with the skeleton's OFFSETs, and Footfall reads the file back to the same positions.
TEST(BvhWriter, WritesTranslationChannelsAsTheFullLocalTranslation) {
  const core::RawClip source = read_fixture("good/replace_translation_every_joint.bvh");
  auto clip = core::build_clip(source);
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  ASSERT_EQ(clip->info.translation_convention, core::TranslationConvention::ReplaceOffset);
  const std::string text = format_bvh(clip->skeleton, clip->motion);
  auto raw = parse_bvh(text, "written.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  for (int j = 0; j < clip->skeleton.num_joints(); ++j) {
    const core::Joint& joint = clip->skeleton.joints[static_cast<size_t>(j)];
    if (joint.end_site) continue;
    EXPECT_EQ(written_joint(*raw, joint.name).offset, joint.offset) << joint.name;
    for (int f = 0; f < clip->motion.num_frames; ++f) {
      const Eigen::Vector3d& t = clip->motion.translation(f, j);
      EXPECT_EQ(channel_value(*raw, f, joint.name, ChannelType::XPosition), t.x()) << joint.name << " " << f;
      EXPECT_EQ(channel_value(*raw, f, joint.name, ChannelType::YPosition), t.y()) << joint.name << " " << f;
      EXPECT_EQ(channel_value(*raw, f, joint.name, ChannelType::ZPosition), t.z()) << joint.name << " " << f;
    }
  }
  expect_same_positions(clip->skeleton, clip->motion, text, 1e-9);  // centimetres
}

// A moving root with a non-zero OFFSET and no other translated joint: Footfall's reader
// would add the channels to that OFFSET, so it is written as 0 where the root has
// translation channels; the channels still hold the root's position.
TEST(BvhWriter, ZeroesTheOffsetWhereFootfallWouldAddTheTranslation) {
  const std::vector<ChannelType> zxy = {ChannelType::ZRotation, ChannelType::XRotation, ChannelType::YRotation};
  std::vector<ChannelType> six = {ChannelType::XPosition, ChannelType::YPosition, ChannelType::ZPosition};
  six.insert(six.end(), zxy.begin(), zxy.end());
  core::Skeleton s;
  s.joints = {make_joint("Hips", -1, Eigen::Vector3d(3.0, 90.0, -5.0), six, "ZXY"),
              make_joint("Spine", 0, Eigen::Vector3d(0.0, 10.0, 1.0), zxy, "ZXY"),
              make_joint("Spine_End", 1, Eigen::Vector3d(0.0, 8.0, 0.0), {}, "ZYX", true)};
  const core::Joint& spine = s.joints[1];
  const core::Joint& end = s.joints[2];
  core::Motion m;
  m.resize(4, 3);
  for (int f = 0; f < 4; ++f) {
    m.translation(f, 0) = Eigen::Vector3d(3.0 + 20.0 * f, 90.0 + f, -5.0 + 2.0 * f);
    m.rotation(f, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * f, Eigen::Vector3d::UnitY()));
    m.translation(f, 1) = spine.offset;
    m.rotation(f, 1) = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * f, Eigen::Vector3d::UnitX()));
    m.translation(f, 2) = end.offset;
  }
  const std::string text = format_bvh(s, m);
  auto raw = parse_bvh(text, "root.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->joints[0].joint.offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(raw->joints[1].joint.offset, spine.offset);
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(channel_value(*raw, f, "Hips", ChannelType::XPosition), m.translation(f, 0).x());
    EXPECT_EQ(channel_value(*raw, f, "Hips", ChannelType::YPosition), m.translation(f, 0).y());
    EXPECT_EQ(channel_value(*raw, f, "Hips", ChannelType::ZPosition), m.translation(f, 0).z());
  }
  expect_same_positions(s, m, text, 1e-12);
}

// assimp reads translation channels only on a joint with six channels, and a retarget
// moves the root even where the source had no translation channel on it: the root and
// every translated joint get six channels, every rotated joint three.
TEST(BvhWriter, GivesTheRootAndTranslatedJointsSixChannels) {
  core::Skeleton s;
  s.joints = {make_joint("root", -1, Eigen::Vector3d::Zero(), {ChannelType::ZRotation}),  // no translation
              make_joint("slider", 0, Eigen::Vector3d(0.0, 2.0, 0.0), {ChannelType::YPosition}),  // one axis
              make_joint("hinge", 1, Eigen::Vector3d(1.0, 0.0, 0.0), {ChannelType::XRotation}, "XYZ"),
              make_joint("hinge_End", 2, Eigen::Vector3d(0.0, -1.0, 0.0), {}, "ZYX", true)};
  const core::Joint& hinge = s.joints[2];
  const core::Joint& end = s.joints[3];
  const core::Skeleton bvh = bvh_compatible_skeleton(s);
  const std::vector<ChannelType> six_zyx = {ChannelType::XPosition, ChannelType::YPosition, ChannelType::ZPosition,
                                            ChannelType::ZRotation, ChannelType::YRotation, ChannelType::XRotation};
  EXPECT_EQ(bvh.joints[0].channels, six_zyx);
  EXPECT_EQ(bvh.joints[1].channels, six_zyx);
  EXPECT_EQ(bvh.joints[2].channels,
            (std::vector<ChannelType>{ChannelType::XRotation, ChannelType::YRotation, ChannelType::ZRotation}));
  EXPECT_TRUE(bvh.joints[3].channels.empty());

  // Motion none of the source channels could hold: the root lifted (a ground match), the
  // hinge turned about Y (a solver's answer). The file keeps it.
  core::Motion m;
  m.resize(2, 4);
  for (int f = 0; f < 2; ++f) {
    m.translation(f, 0) = Eigen::Vector3d(0.0, 0.25 * f, 0.0);
    m.translation(f, 1) = Eigen::Vector3d(0.0, 2.0 + f, 0.0);
    m.translation(f, 2) = hinge.offset;
    m.translation(f, 3) = end.offset;
    m.rotation(f, 2) = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * f, Eigen::Vector3d::UnitY()));
  }
  expect_same_positions(s, m, format_bvh(s, m), 1e-12);
}

TEST(BvhWriter, WritesFilesAtomically) {
  const core::RawClip raw = read_fixture("good/three_joints.bvh");
  const auto dir = test::temp_dir("bvh_writer");
  const std::string path = (dir / "out.bvh").string();
  const std::string text = format_bvh(skeleton_of(raw), raw.values, 2, raw.frame_time_s);
  ASSERT_TRUE(write_bvh_file(path, text).ok());
  auto back = read_file_bytes(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, text);
  // Only the final file is left: no temporary beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
