// Shared declarations of the footfall Python extension module (footfall._footfall).
//
// The bindings are an edge, like the CLI: they convert Python values into core's and
// pipeline's types (one meaning for every name, read from core's tables) and call the same
// functions the commands call. Bad input becomes footfall.Error (errors.cpp); work that
// takes time runs with the GIL released and touches no Python object meanwhile.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include <pybind11/pybind11.h>

#include "core/error.h"
#include "core/retarget.h"
#include "pipeline/load_clip.h"
#include "pipeline/retarget_clip.h"

namespace footfall::python {

namespace py = pybind11;

// A core::Error on its way to Python: thrown by the bindings, translated into
// footfall.Error (footfall.FileError for ErrorCode::Io) by the translator bind_errors
// registers. Safe to throw with the GIL released.
class ErrorException : public std::exception {
 public:
  explicit ErrorException(core::Error error) : error_(std::move(error)), text_(core::format_error(error_)) {}
  const core::Error& error() const { return error_; }
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  core::Error error_;
  std::string text_;
};

[[noreturn]] inline void raise(core::Error error) { throw ErrorException(std::move(error)); }
[[noreturn]] inline void raise_invalid(std::string message, std::string file = "") {
  raise(core::make_error(core::ErrorCode::InvalidArgument, std::move(file), 0, 0, std::move(message)));
}

template <typename T>
T value_or_raise(core::Result<T>&& result) {
  if (!result.ok()) raise(std::move(result.error()));
  return std::move(result).value();
}
inline void ok_or_raise(const core::Status& status) {
  if (!status.ok()) raise(status.error());
}

// Text from files (joint names, messages quoting a file) as a Python str: UTF-8, with any
// invalid byte replaced rather than failing.
py::str text(std::string_view s);

// The Python exception object of class footfall.errors.<cls_name> for error, without raising
// it: str() = text, or core::format_error(error) when text is empty; extra keyword
// arguments go to its constructor.
py::object make_error_object(const core::Error& error, const char* cls_name, const py::dict& extra = {},
                             std::string_view text = {});
// Raises obj (a Python exception object) into the interpreter. Needs the GIL.
[[noreturn]] void raise_object(const py::object& obj);

// A read clip: immutable once made, shared by every Clip object and Result made from it.
struct ClipHandle {
  std::shared_ptr<const pipeline::LoadedClip> loaded;
};

// A retargeted clip and what it was made from. The retargeted motion and its poses never
// change after retarget(); measure() writes run.metrics and run.invariants under `measuring`.
struct ResultData {
  std::shared_ptr<const pipeline::LoadedClip> source;
  pipeline::RetargetRun run;
  core::RetargetOptions options;
  std::string target;  // as given: a spec, a file's path, or the canonical spec of a dict
  std::mutex measuring;
};
struct ResultHandle {
  std::shared_ptr<ResultData> data;
};

void bind_errors(py::module_& m);    // the translator into footfall.Error
void bind_clip(py::module_& m);      // Clip, Result, read()
void bind_retarget(py::module_& m);  // retarget(), sample_targets(), the names of methods and presets
void bind_measure(py::module_& m);   // measure()
void bind_run(py::module_& m);       // run()
void bind_humanml3d(py::module_& m); // humanml3d(), humanml3d_offsets(), humanml3d_stats()

}  // namespace footfall::python
