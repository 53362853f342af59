#include "io/asf_amc/asf_reader.h"

#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/clip.h"
#include "io/asf_amc/text_scan.h"
#include "io/file_bytes.h"

namespace footfall::io {
namespace {

using asf_amc_detail::equals_ignore_case;
using asf_amc_detail::is_blank_or_comment;
using asf_amc_detail::LineReader;
using asf_amc_detail::NumberStatus;
using asf_amc_detail::Token;
using core::Axis;
using core::ChannelType;
using core::ErrorCode;
using core::RotationOrder;

// Private unwinding: thrown inside the parser, caught in parse_asf.
struct ParseFailure {
  core::Error error;
};

// A token for a message: printable and short, so binary garbage stays readable.
std::string shown(std::string_view text) {
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > 40) out += "...";
  return out + "'";
}

// The rotation order (outermost first) for rotations written in application order, i.e.
// the reverse of the written axes, with the axes not written (angle always 0) appended.
RotationOrder composition_order(const std::vector<Axis>& written) {
  RotationOrder order;
  bool used[3] = {false, false, false};
  size_t k = 0;
  for (size_t i = written.size(); i-- > 0;) {
    order.axes[k++] = written[i];
    used[static_cast<int>(written[i])] = true;
  }
  for (int a = 0; a < 3; ++a) {
    if (!used[a]) order.axes[k++] = static_cast<Axis>(a);
  }
  return order;
}

// C for `axis ax ay az <order>`: angles by axis (X, Y, Z) in radians, written_order e.g. "XYZ".
Eigen::Quaterniond axis_quaternion(const Eigen::Vector3d& angles_rad, const RotationOrder& written) {
  const RotationOrder order =
      composition_order({written.axes[0], written.axes[1], written.axes[2]});
  const Eigen::Vector3d ordered(angles_rad[static_cast<int>(order.axes[0])],
                                angles_rad[static_cast<int>(order.axes[1])],
                                angles_rad[static_cast<int>(order.axes[2])]);
  return core::euler_to_quaternion(ordered, order);
}

enum class Section { None, Units, Documentation, Root, BoneData, Hierarchy, Skipped };

struct PendingBone {
  AsfBone bone;
  bool has_name = false;
  bool has_direction = false;
  bool has_length = false;
  bool has_dof = false;
  bool has_axis = false;
  int limits_remaining = 0;  // numbers still expected by an open `limits` list
};

class AsfParser {
 public:
  AsfParser(std::string_view text, const std::string& path) : reader_(text), path_(path) {}

  AsfSkeleton parse() {
    std::string_view line;
    while (reader_.next(&line)) {
      line_ = reader_.line_number();
      if (is_blank_or_comment(line)) continue;
      tokenize(line);
      if (tokens_.empty()) continue;
      const Token& first = tokens_[0];
      if (in_bone_ && bone_.limits_remaining > 0) {
        if (first.text[0] == '(' || is_number_like(first.text)) {
          read_limits(0);
          continue;
        }
        fail(ErrorCode::AsfSyntax, first.column,
             "the limits of bone " + shown(bone_.bone.name) + " list fewer ranges than its dofs");
      }
      if (first.text[0] == ':') {
        if (in_bone_ || in_hierarchy_block_) {
          fail(ErrorCode::AsfSyntax, first.column,
               "section " + shown(first.text) + " starts inside a begin/end block");
        }
        start_section();
        continue;
      }
      switch (section_) {
        case Section::None:
          fail(ErrorCode::AsfSyntax, first.column,
               "expected a ':' section keyword, found " + shown(first.text));
        case Section::Units: units_line(); break;
        case Section::Root: root_line(); break;
        case Section::BoneData: bone_line(); break;
        case Section::Hierarchy: hierarchy_line(); break;
        case Section::Documentation:
        case Section::Skipped: break;
      }
    }
    line_ = reader_.line_number();
    if (in_bone_ && bone_.limits_remaining > 0) {
      fail(ErrorCode::UnexpectedEnd, 0, "the file ends inside the limits of a bone");
    }
    if (in_bone_) fail(ErrorCode::UnexpectedEnd, 0, "the file ends inside a bone's begin/end block");
    if (in_hierarchy_block_) {
      fail(ErrorCode::UnexpectedEnd, 0, "the file ends inside the :hierarchy begin/end block");
    }
    if (root_line_ == 0) fail(ErrorCode::AsfSyntax, 0, "the file has no :root section");
    if (!root_has_order_) {
      fail_at(ErrorCode::AsfSyntax, root_line_, 0, "the :root section has no 'order' line");
    }
    return build();
  }

 private:
  [[noreturn]] void fail(ErrorCode code, int column, std::string message) {
    fail_at(code, line_, column, std::move(message));
  }
  [[noreturn]] void fail_at(ErrorCode code, int line, int column, std::string message) {
    throw ParseFailure{core::make_error(code, path_, line, column, std::move(message))};
  }

  void tokenize(std::string_view line) {
    tokens_.clear();
    size_t pos = 0;
    Token t;
    while (asf_amc_detail::next_token(line, &pos, &t)) tokens_.push_back(t);
  }

  static bool is_number_like(std::string_view t) {
    const char c = t[0];
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
  }

  double number(const Token& t, bool allow_infinite = false) {
    double v = 0.0;
    switch (asf_amc_detail::parse_double(t.text, &v)) {
      case NumberStatus::Ok: return v;
      case NumberStatus::NonFinite:
        if (allow_infinite && std::isinf(v)) return v;
        fail(ErrorCode::NonFinite, t.column, "expected a finite number, found " + shown(t.text));
      case NumberStatus::Bad: break;
    }
    fail(ErrorCode::BadNumber, t.column, "expected a number, found " + shown(t.text));
  }

  // Checks that the line is `key` followed by exactly n values.
  void expect_values(size_t n) {
    if (tokens_.size() < n + 1) {
      fail(ErrorCode::AsfSyntax, tokens_[0].column,
           shown(tokens_[0].text) + " needs " + std::to_string(n) + " value(s)");
    }
    if (tokens_.size() > n + 1) {
      fail(ErrorCode::AsfSyntax, tokens_[n + 1].column,
           "unexpected " + shown(tokens_[n + 1].text) + " after " + shown(tokens_[0].text));
    }
  }

  // A number that places or shapes the skeleton: finite and within core::kMaxAbsValue.
  double geometry_number(const Token& t, std::string_view what) {
    const double v = number(t);
    if (!core::plausible_value(v)) throw ParseFailure{core::implausible_value(v, path_, line_, t.column, what, t.text)};
    return v;
  }

  // The open bone in a message: its name, or where it begins when the name comes later.
  std::string bone_label() const {
    if (bone_.has_name) return shown(bone_.bone.name);
    return "begun on line " + std::to_string(bone_.bone.line);
  }

  Eigen::Vector3d vector3(size_t first, std::string_view what) {
    return {geometry_number(tokens_[first], what), geometry_number(tokens_[first + 1], what),
            geometry_number(tokens_[first + 2], what)};
  }

  double to_rad(double angle) const {
    return angle_unit_ == core::AngleUnit::Degrees ? core::deg_to_rad(angle) : angle;
  }

  RotationOrder written_order(const Token& t) {
    RotationOrder order;
    if (!RotationOrder::parse(t.text, &order)) {
      fail(ErrorCode::AsfSyntax, t.column,
           "expected a rotation order such as XYZ, found " + shown(t.text));
    }
    return order;
  }

  void start_section() {
    const Token& k = tokens_[0];
    const std::string_view key = k.text;
    if (equals_ignore_case(key, ":version")) {
      if (tokens_.size() > 1) version_ = std::string(tokens_[1].text);
      section_ = Section::Skipped;
    } else if (equals_ignore_case(key, ":name")) {
      if (tokens_.size() > 1) name_ = std::string(tokens_[1].text);
      section_ = Section::Skipped;
    } else if (equals_ignore_case(key, ":units")) {
      section_ = Section::Units;
    } else if (equals_ignore_case(key, ":documentation")) {
      section_ = Section::Documentation;
    } else if (equals_ignore_case(key, ":root")) {
      if (root_line_ != 0) fail(ErrorCode::AsfSyntax, k.column, "a second :root section");
      root_line_ = line_;
      section_ = Section::Root;
    } else if (equals_ignore_case(key, ":bonedata")) {
      section_ = Section::BoneData;
    } else if (equals_ignore_case(key, ":hierarchy")) {
      section_ = Section::Hierarchy;
      hierarchy_done_ = false;
    } else {
      section_ = Section::Skipped;  // e.g. :skin; its content does not concern the skeleton
    }
    if (section_ != Section::Skipped && tokens_.size() > 1 && section_ != Section::Documentation) {
      fail(ErrorCode::AsfSyntax, tokens_[1].column,
           "unexpected " + shown(tokens_[1].text) + " after " + shown(key));
    }
  }

  void units_line() {
    const Token& k = tokens_[0];
    if (equals_ignore_case(k.text, "length")) {
      expect_values(1);
      const double v = number(tokens_[1]);
      if (!(v > 0.0)) fail(ErrorCode::AsfSyntax, tokens_[1].column, "the length unit must be positive");
      length_unit_ = v;
    } else if (equals_ignore_case(k.text, "angle")) {
      expect_values(1);
      if (equals_ignore_case(tokens_[1].text, "deg")) {
        angle_unit_ = core::AngleUnit::Degrees;
      } else if (equals_ignore_case(tokens_[1].text, "rad")) {
        angle_unit_ = core::AngleUnit::Radians;
      } else {
        fail(ErrorCode::AsfSyntax, tokens_[1].column,
             "expected angle unit 'deg' or 'rad', found " + shown(tokens_[1].text));
      }
      if (bones_.size() > 0 || root_line_ != 0) {
        // Angles already read were converted with the old unit.
        fail(ErrorCode::AsfSyntax, k.column, "the angle unit must come before :root and :bonedata");
      }
    } else if (equals_ignore_case(k.text, "mass")) {
      expect_values(1);
      (void)number(tokens_[1]);
    } else {
      fail(ErrorCode::AsfSyntax, k.column, "unknown unit " + shown(k.text));
    }
  }

  void root_line() {
    const Token& k = tokens_[0];
    if (equals_ignore_case(k.text, "order")) {
      if (root_has_order_) fail(ErrorCode::AsfSyntax, k.column, "a second 'order' line");
      root_has_order_ = true;
      std::vector<Axis> rotations;
      bool seen[6] = {false, false, false, false, false, false};
      for (size_t i = 1; i < tokens_.size(); ++i) {
        static constexpr std::array<std::string_view, 6> kNames = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
        int found = -1;
        for (int n = 0; n < 6; ++n) {
          if (equals_ignore_case(tokens_[i].text, kNames[static_cast<size_t>(n)])) found = n;
        }
        if (found < 0) {
          fail(ErrorCode::AsfSyntax, tokens_[i].column,
               "expected TX, TY, TZ, RX, RY or RZ, found " + shown(tokens_[i].text));
        }
        if (seen[found]) fail(ErrorCode::AsfSyntax, tokens_[i].column, "a repeated root channel");
        seen[found] = true;
        root_channels_.push_back(static_cast<ChannelType>(found));
        if (found >= 3) rotations.push_back(static_cast<Axis>(found - 3));
      }
      root_rotation_order_ = composition_order(rotations);
    } else if (equals_ignore_case(k.text, "axis")) {
      expect_values(1);
      root_axis_order_ = written_order(tokens_[1]);
    } else if (equals_ignore_case(k.text, "position")) {
      expect_values(3);
      root_position_ = vector3(1, "a component of the :root 'position'");
    } else if (equals_ignore_case(k.text, "orientation")) {
      expect_values(3);
      root_orientation_ = vector3(1, "a component of the :root 'orientation'");
    } else {
      fail(ErrorCode::AsfSyntax, k.column, "unknown :root keyword " + shown(k.text));
    }
  }

  void bone_line() {
    const Token& k = tokens_[0];
    if (!in_bone_) {
      if (!equals_ignore_case(k.text, "begin")) {
        fail(ErrorCode::AsfSyntax, k.column, "expected 'begin' of a bone, found " + shown(k.text));
      }
      expect_values(0);
      if (bones_.size() >= static_cast<size_t>(kMaxAsfBones)) {
        fail(ErrorCode::TooLarge, k.column,
             "more than " + std::to_string(kMaxAsfBones) + " bones");
      }
      in_bone_ = true;
      bone_ = PendingBone{};
      bone_.bone.line = line_;
      return;
    }
    AsfBone& b = bone_.bone;
    if (equals_ignore_case(k.text, "end")) {
      expect_values(0);
      finish_bone();
    } else if (equals_ignore_case(k.text, "id")) {
      expect_values(1);
      std::int64_t id = 0;
      if (!asf_amc_detail::parse_int64(tokens_[1].text, &id) || id < INT32_MIN || id > INT32_MAX) {
        fail(ErrorCode::BadNumber, tokens_[1].column, "expected a bone id, found " + shown(tokens_[1].text));
      }
      b.id = static_cast<int>(id);
    } else if (equals_ignore_case(k.text, "name")) {
      expect_values(1);
      if (bone_.has_name) fail(ErrorCode::AsfSyntax, k.column, "a second 'name' in one bone");
      b.name = std::string(tokens_[1].text);
      bone_.has_name = true;
    } else if (equals_ignore_case(k.text, "direction")) {
      expect_values(3);
      b.direction = vector3(1, "a component of the 'direction' of bone " + bone_label());
      bone_.has_direction = true;
    } else if (equals_ignore_case(k.text, "length")) {
      expect_values(1);
      b.length = geometry_number(tokens_[1], "the 'length' of bone " + bone_label());
      if (b.length < 0.0) fail(ErrorCode::AsfSyntax, tokens_[1].column, "a bone length cannot be negative");
      bone_.has_length = true;
    } else if (equals_ignore_case(k.text, "axis")) {
      expect_values(4);
      b.axis_angles = vector3(1, "a component of the 'axis' of bone " + bone_label());
      const RotationOrder written = written_order(tokens_[4]);
      b.axis_order = std::string(written.name());
      b.axis_rotation = axis_quaternion(
          Eigen::Vector3d(to_rad(b.axis_angles.x()), to_rad(b.axis_angles.y()), to_rad(b.axis_angles.z())),
          written);
      bone_.has_axis = true;
    } else if (equals_ignore_case(k.text, "dof")) {
      if (bone_.has_dof) fail(ErrorCode::AsfSyntax, k.column, "a second 'dof' in one bone");
      bone_.has_dof = true;
      bool seen[3] = {false, false, false};
      for (size_t i = 1; i < tokens_.size(); ++i) {
        const std::string_view d = tokens_[i].text;
        int axis = -1;
        if (equals_ignore_case(d, "rx")) axis = 0;
        if (equals_ignore_case(d, "ry")) axis = 1;
        if (equals_ignore_case(d, "rz")) axis = 2;
        if (axis < 0) {
          if (equals_ignore_case(d, "tx") || equals_ignore_case(d, "ty") || equals_ignore_case(d, "tz") ||
              equals_ignore_case(d, "l")) {
            fail(ErrorCode::AsfSyntax, tokens_[i].column,
                 "dof " + shown(d) + " (bone translation or length) is not supported");
          }
          fail(ErrorCode::AsfSyntax, tokens_[i].column, "unknown dof " + shown(d));
        }
        if (seen[axis]) fail(ErrorCode::AsfSyntax, tokens_[i].column, "a repeated dof " + shown(d));
        seen[axis] = true;
        b.dofs.push_back(static_cast<ChannelType>(static_cast<int>(ChannelType::XRotation) + axis));
      }
    } else if (equals_ignore_case(k.text, "limits")) {
      if (!bone_.has_dof) fail(ErrorCode::AsfSyntax, k.column, "'limits' before 'dof'");
      if (!b.limits.empty()) fail(ErrorCode::AsfSyntax, k.column, "a second 'limits' in one bone");
      bone_.limits_remaining = 2 * static_cast<int>(b.dofs.size());
      limit_values_.clear();
      read_limits(1);
    } else if (equals_ignore_case(k.text, "bodymass") || equals_ignore_case(k.text, "cofmass")) {
      // Optional Acclaim keywords with no bearing on kinematics.
    } else {
      fail(ErrorCode::AsfSyntax, k.column, "unknown bone keyword " + shown(k.text));
    }
  }

  // Consumes limit numbers from tokens_[first...]; parentheses are separators.
  void read_limits(size_t first) {
    for (size_t i = first; i < tokens_.size(); ++i) {
      std::string_view t = tokens_[i].text;
      int column = tokens_[i].column;
      while (!t.empty() && t.front() == '(') {
        t.remove_prefix(1);
        ++column;
      }
      while (!t.empty() && t.back() == ')') t.remove_suffix(1);
      if (t.empty()) continue;
      if (bone_.limits_remaining <= 0) {
        fail(ErrorCode::AsfSyntax, column, "the limits list more ranges than the bone has dofs");
      }
      limit_values_.push_back(number(Token{t, column}, /*allow_infinite=*/true));
      --bone_.limits_remaining;
    }
    if (bone_.limits_remaining == 0) {
      auto& limits = bone_.bone.limits;
      for (size_t i = 0; i + 1 < limit_values_.size(); i += 2) {
        limits.emplace_back(limit_values_[i], limit_values_[i + 1]);
      }
    }
  }

  void finish_bone() {
    AsfBone& b = bone_.bone;
    if (!bone_.has_name) fail(ErrorCode::AsfSyntax, tokens_[0].column, "a bone without 'name'");
    if (!bone_.has_direction) {
      fail(ErrorCode::AsfSyntax, tokens_[0].column, "bone " + shown(b.name) + " has no 'direction'");
    }
    if (!bone_.has_length) {
      fail(ErrorCode::AsfSyntax, tokens_[0].column, "bone " + shown(b.name) + " has no 'length'");
    }
    if (equals_ignore_case(b.name, "root")) {
      fail_at(ErrorCode::AsfSyntax, b.line, 0, "a bone cannot be named 'root'");
    }
    const double norm = b.direction.norm();
    b.direction = norm > 1e-12 ? Eigen::Vector3d(b.direction / norm) : Eigen::Vector3d::Zero();
    if (!by_name_.emplace(b.name, static_cast<int>(bones_.size())).second) {
      fail_at(ErrorCode::AsfSyntax, b.line, 0, "a second bone named " + shown(b.name));
    }
    bones_.push_back(std::move(b));
    hierarchy_line_.push_back(0);
    children_.emplace_back();
    in_bone_ = false;
  }

  void hierarchy_line() {
    const Token& k = tokens_[0];
    if (!in_hierarchy_block_) {
      if (hierarchy_done_ || !equals_ignore_case(k.text, "begin")) {
        fail(ErrorCode::AsfSyntax, k.column, "expected 'begin' of the hierarchy, found " + shown(k.text));
      }
      expect_values(0);
      in_hierarchy_block_ = true;
      return;
    }
    if (equals_ignore_case(k.text, "end")) {
      expect_values(0);
      in_hierarchy_block_ = false;
      hierarchy_done_ = true;
      return;
    }
    int parent = -1;
    if (k.text != "root") {
      const auto it = by_name_.find(std::string(k.text));
      if (it == by_name_.end()) fail(ErrorCode::AsfSyntax, k.column, "unknown bone " + shown(k.text));
      parent = it->second;
    }
    for (size_t i = 1; i < tokens_.size(); ++i) {
      const Token& c = tokens_[i];
      const auto it = by_name_.find(std::string(c.text));
      if (it == by_name_.end()) fail(ErrorCode::AsfSyntax, c.column, "unknown bone " + shown(c.text));
      const int child = it->second;
      AsfBone& cb = bones_[static_cast<size_t>(child)];
      if (hierarchy_line_[static_cast<size_t>(child)] != 0 || child == parent) {
        fail(ErrorCode::AsfSyntax, c.column, "bone " + shown(c.text) + " already has a parent");
      }
      cb.parent = parent;
      hierarchy_line_[static_cast<size_t>(child)] = line_;
      (parent < 0 ? root_children_ : children_[static_cast<size_t>(parent)]).push_back(child);
    }
  }

  // Turns bones into joints (see asf_reader.h), parents first, depth-first in the order
  // the hierarchy lists children. Iterative, so deep files cannot overflow the stack.
  AsfSkeleton build() {
    AsfSkeleton out;
    core::RawClip& raw = out.skeleton_only;
    raw.path = path_;
    raw.skeleton_path = path_;
    raw.format = core::SourceFormat::AsfAmc;
    raw.angle_unit = angle_unit_;
    raw.stated_unit_m = 0.0254 / length_unit_;
    raw.stated_up = core::UpAxis::Y;
    out.name = name_;
    out.version = version_;
    out.angle_unit = angle_unit_;
    out.length_unit = length_unit_;
    out.root_position = root_position_;
    out.root_orientation = root_orientation_;

    std::unordered_set<std::string> names;
    names.insert("root");
    for (const AsfBone& b : bones_) names.insert(b.name);

    core::RawJoint root;
    root.line = root_line_;
    root.joint.name = "root";
    root.joint.offset = root_position_;
    root.joint.channels = root_channels_;
    root.joint.rotation_order = root_rotation_order_;
    root.joint.axis_rotation = axis_quaternion(
        Eigen::Vector3d(to_rad(root_orientation_.x()), to_rad(root_orientation_.y()),
                        to_rad(root_orientation_.z())),
        root_axis_order_);
    raw.joints.push_back(std::move(root));
    raw.joints.reserve(2 * bones_.size() + 1);

    std::vector<int> new_index(bones_.size(), -1);
    std::vector<std::pair<int, int>> stack;  // (bone, depth)
    for (size_t i = root_children_.size(); i-- > 0;) stack.emplace_back(root_children_[i], 1);
    while (!stack.empty()) {
      const auto [bi, depth] = stack.back();
      stack.pop_back();
      AsfBone& b = bones_[static_cast<size_t>(bi)];
      if (depth > kMaxAsfDepth) {
        fail_at(ErrorCode::TooDeep, hierarchy_line_[static_cast<size_t>(bi)], 0,
                "the hierarchy is deeper than " + std::to_string(kMaxAsfDepth) + " bones");
      }
      new_index[static_cast<size_t>(bi)] = static_cast<int>(out.bones.size());
      core::RawJoint j;
      j.line = b.line;
      j.joint.name = b.name;
      if (b.parent < 0) {
        j.joint.parent = 0;
      } else {
        const AsfBone& p = bones_[static_cast<size_t>(b.parent)];
        j.joint.parent = p.joint;
        j.joint.offset = p.direction * p.length;
      }
      j.joint.channels = b.dofs;
      std::vector<Axis> axes;
      for (ChannelType c : b.dofs) axes.push_back(core::channel_axis(c));
      j.joint.rotation_order = composition_order(axes);
      j.joint.axis_rotation = b.axis_rotation;
      b.joint = static_cast<int>(raw.joints.size());
      raw.joints.push_back(std::move(j));
      raw.channels_per_frame += static_cast<int>(b.dofs.size());
      const std::vector<int>& kids = children_[static_cast<size_t>(bi)];
      if (kids.empty()) {
        core::RawJoint e;
        e.line = b.line;
        e.joint.name = b.name + "_end";
        while (names.count(e.joint.name) != 0) e.joint.name += '_';
        names.insert(e.joint.name);
        e.joint.parent = b.joint;
        e.joint.offset = b.direction * b.length;
        e.joint.end_site = true;
        raw.joints.push_back(std::move(e));
      }
      for (size_t i = kids.size(); i-- > 0;) stack.emplace_back(kids[i], depth + 1);
      out.bones.push_back(b);
    }
    raw.channels_per_frame += static_cast<int>(root_channels_.size());
    for (size_t i = 0; i < bones_.size(); ++i) {
      if (new_index[i] < 0) {
        fail_at(ErrorCode::AsfSyntax, bones_[i].line, 0,
                "bone " + shown(bones_[i].name) + " is not attached to the root in :hierarchy");
      }
    }
    for (AsfBone& b : out.bones) {
      if (b.parent >= 0) b.parent = new_index[static_cast<size_t>(b.parent)];
    }
    return out;
  }

  LineReader reader_;
  const std::string& path_;
  int line_ = 0;
  std::vector<Token> tokens_;
  Section section_ = Section::None;

  std::string name_, version_;
  core::AngleUnit angle_unit_ = core::AngleUnit::Degrees;
  double length_unit_ = 1.0;

  int root_line_ = 0;
  bool root_has_order_ = false;
  std::vector<ChannelType> root_channels_;
  RotationOrder root_rotation_order_;
  RotationOrder root_axis_order_{{Axis::X, Axis::Y, Axis::Z}};
  Eigen::Vector3d root_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation_ = Eigen::Vector3d::Zero();

  bool in_bone_ = false;
  PendingBone bone_;
  std::vector<double> limit_values_;
  std::vector<AsfBone> bones_;  // in file order
  std::unordered_map<std::string, int> by_name_;
  std::vector<int> hierarchy_line_;            // per bone: line that gave it a parent, 0 = none
  std::vector<std::vector<int>> children_;     // per bone, in hierarchy order
  std::vector<int> root_children_;
  bool in_hierarchy_block_ = false;
  bool hierarchy_done_ = false;
};

}  // namespace

core::Result<AsfSkeleton> parse_asf(std::string_view text, const std::string& path) {
  try {
    AsfParser parser(text, path);
    return parser.parse();
  } catch (ParseFailure& failure) {
    return std::move(failure.error);
  } catch (const std::bad_alloc&) {
    return core::make_error(ErrorCode::TooLarge, path, 0, 0, "out of memory while reading the skeleton");
  }
}

core::Result<AsfSkeleton> read_asf(const std::string& path) {
  core::Result<std::string> bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_asf(*bytes, path);
}

}  // namespace footfall::io
