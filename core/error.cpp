#include "core/error.h"

namespace footfall::core {

std::string_view error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io: return "io";
    case ErrorCode::Syntax: return "syntax";
    case ErrorCode::UnexpectedEnd: return "unexpected_end";
    case ErrorCode::BadNumber: return "bad_number";
    case ErrorCode::NonFinite: return "non_finite";
    case ErrorCode::ValueRange: return "value_range";
    case ErrorCode::EmptyClip: return "empty_clip";
    case ErrorCode::ChannelCount: return "channel_count";
    case ErrorCode::UnknownChannel: return "unknown_channel";
    case ErrorCode::FrameCount: return "frame_count";
    case ErrorCode::FrameTime: return "frame_time";
    case ErrorCode::Hierarchy: return "hierarchy";
    case ErrorCode::TooDeep: return "too_deep";
    case ErrorCode::TooLarge: return "too_large";
    case ErrorCode::AsfSyntax: return "asf.syntax";
    case ErrorCode::AmcBoneCount: return "amc.bone_count";
    case ErrorCode::AmcUnknownBone: return "amc.unknown_bone";
    case ErrorCode::SkeletonNotFound: return "amc.skeleton_not_found";
    case ErrorCode::LegNotFound: return "leg_not_found";
    case ErrorCode::Mapping: return "mapping";
    case ErrorCode::Config: return "config";
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::LimitExceeded: return "limit_exceeded";
    case ErrorCode::Internal: return "internal";
  }
  return "unknown";
}

std::string format_error(const Error& error) {
  std::string out = error.file.empty() ? std::string("<input>") : error.file;
  if (error.line > 0) {
    out += ':' + std::to_string(error.line);
    if (error.column > 0) out += ':' + std::to_string(error.column);
  }
  out += ": error: ";
  out += error.message;
  out += " [";
  out += error_code_name(error.code);
  out += ']';
  return out;
}

}  // namespace footfall::core
