// Error and Result: plain data that every layer passes along.
//
// Bad input is reported, never thrown across a public boundary: public core and io
// functions return Result<T>, which holds either a value or an Error that names the file,
// the 1-based line and column (0 = not tied to a position) and one sentence of message.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace footfall::core {

// Stable error codes: tests check these, never the wording of a message.
enum class ErrorCode {
  Io,                 // the file could not be opened or read
  Syntax,             // an unexpected token
  UnexpectedEnd,      // the file ended inside a construct
  BadNumber,          // a token that should be a number is not one
  NonFinite,          // NaN or infinity in the data
  ValueRange,         // a finite value no motion file plausibly holds (see core::kMaxAbsValue)
  EmptyClip,          // a motion file with no frames, or none left after trimming
  ChannelCount,       // CHANNELS count missing, out of range or not matching
  UnknownChannel,     // a channel name that is not one of the six BVH channels
  FrameCount,         // frame count negative, huge, or not matching the data
  FrameTime,          // frame time zero, negative or non-finite
  Hierarchy,          // unbalanced braces, duplicate names, no joints
  TooDeep,            // hierarchy nesting beyond the supported depth
  TooLarge,           // a size that would need memory out of proportion to the file
  AsfSyntax,          // ASF-specific structure problem
  AmcBoneCount,       // an AMC frame does not list the bones the skeleton has
  AmcUnknownBone,     // an AMC line names a bone the skeleton lacks
  SkeletonNotFound,   // an AMC file whose ASF skeleton cannot be located
  LegNotFound,        // a leg chain could not be identified
  Mapping,            // a joint map that names missing joints
  Config,             // a configuration error (the file is the config)
  InvalidArgument,    // a caller-supplied option out of range
  LimitExceeded,      // a clip over a limit the caller set (a run's `limits:`)
  Internal,           // a bug caught at a boundary
};

// Short dotted name of a code, e.g. "bvh.syntax"-style names used in printed errors.
std::string_view error_code_name(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Internal;
  std::string file;       // path exactly as the user gave it
  int line = 0;           // 1-based; 0 = not tied to a position
  int column = 0;         // 1-based; 0 = not tied to a position
  std::string message;    // one sentence: what was expected, what was found
};

// "path:line:col: error: message [code]" (line/col omitted when 0), as compilers print.
std::string format_error(const Error& error);

// Value or Error. Small stand-in for std::expected (C++23).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::in_place_index<0>, std::move(value)) {}          // NOLINT
  Result(Error error) : data_(std::in_place_index<1>, std::move(error)) {}      // NOLINT

  bool ok() const { return data_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<0>(data_); }
  const T& value() const& { assert(ok()); return std::get<0>(data_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { assert(!ok()); return std::get<1>(data_); }
  Error& error() { assert(!ok()); return std::get<1>(data_); }

 private:
  std::variant<T, Error> data_;
};

// Result for operations with no value.
struct Ok {};
using Status = Result<Ok>;

inline Error make_error(ErrorCode code, std::string file, int line, int column,
                        std::string message) {
  return Error{code, std::move(file), line, column, std::move(message)};
}

}  // namespace footfall::core
