// The extension module footfall._footfall; the package footfall (tools/python/footfall)
// re-exports it. docs/python.md shows the API at work.
#include <pybind11/pybind11.h>

#include "tools/python/bindings/bindings.h"

PYBIND11_MODULE(_footfall, m) {
  m.doc() = "Footfall's C++ core and pipeline: read, retarget, measure, sample_targets, run.";
  m.attr("__version__") = FOOTFALL_VERSION;
  footfall::python::bind_errors(m);
  footfall::python::bind_clip(m);
  footfall::python::bind_retarget(m);
  footfall::python::bind_measure(m);
  footfall::python::bind_run(m);
  footfall::python::bind_humanml3d(m);
}
