#include <pybind11/pybind11.h>

#include "tools/python/bindings/bindings.h"

namespace footfall::python {

py::str text(std::string_view s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
  if (o == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

py::object make_error_object(const core::Error& error, const char* cls_name, const py::dict& extra,
                             std::string_view shown) {
  py::object cls = py::module_::import("footfall.errors").attr(cls_name);
  py::dict kwargs;
  for (auto item : extra) kwargs[item.first] = item.second;
  kwargs["path"] = text(error.file);
  kwargs["line"] = error.line;
  kwargs["column"] = error.column;
  kwargs["code"] = text(core::error_code_name(error.code));
  kwargs["message"] = text(error.message);
  return cls(shown.empty() ? text(core::format_error(error)) : text(shown), **kwargs);
}

void raise_object(const py::object& obj) {
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(obj.ptr())), obj.ptr());
  throw py::error_already_set();
}

void bind_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const ErrorException& e) {
      const core::Error& error = e.error();
      py::object obj = make_error_object(error, error.code == core::ErrorCode::Io ? "FileError" : "Error");
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(obj.ptr())), obj.ptr());
    }
  });
}

}  // namespace footfall::python
