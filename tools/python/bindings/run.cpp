// footfall.run(): a whole library through `footfall run`'s pipeline (pipeline/run.h).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/file_bytes.h"
#include "pipeline/config.h"
#include "pipeline/run.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

// footfall.Error for a config that cannot run: the first problem's position and message;
// str() lists every problem, one compiler-style line each (as `footfall run` prints them).
[[noreturn]] void raise_config_errors(const std::string& path, const std::vector<pipeline::ConfigError>& errors) {
  const pipeline::ConfigError& first = errors.front();
  const core::Error error = core::make_error(core::ErrorCode::Config, path, first.line, first.column,
                                             first.key_path.empty() ? first.message : first.key_path + ": " + first.message);
  std::string lines = pipeline::format_config_errors(path, errors);
  while (!lines.empty() && lines.back() == '\n') lines.pop_back();
  raise_object(make_error_object(error, "Error", {}, lines));
}

py::object run(const std::filesystem::path& config, const std::optional<std::vector<std::filesystem::path>>& input,
               const std::optional<std::filesystem::path>& out, std::optional<int> threads) {
  const std::string path = config.string();
  if (threads && *threads < 0) raise_invalid("threads: expected a count >= 0 (0 = all hardware threads), got " +
                                             std::to_string(*threads));
  std::vector<std::string> inputs;
  if (input) {
    for (const auto& p : *input) inputs.push_back(p.string());
  }
  pipeline::RunRequest request;
  pipeline::RunOutcome outcome;
  std::string manifest_text;
  {
    py::gil_scoped_release release;
    pipeline::LoadedConfig loaded = pipeline::load_config_file(path);
    if (!loaded.errors.empty()) {
      outcome.config_errors = std::move(loaded.errors);
    } else {
      pipeline::apply_cli_overrides(loaded.config, inputs, out ? out->string() : std::string(), threads);
      request.config = std::move(loaded.config);
      request.footfall_version = FOOTFALL_VERSION;
      request.config_arg = path;
      request.input_args = inputs;
      outcome = pipeline::run_pipeline(request);
    }
    if (outcome.config_errors.empty()) {
      const std::string manifest = (std::filesystem::path(outcome.summary.out_dir) / "manifest.json").string();
      manifest_text = value_or_raise(io::read_file_bytes(manifest));
    }
  }
  if (!outcome.config_errors.empty()) raise_config_errors(path, outcome.config_errors);
  py::object manifest = py::module_::import("json").attr("loads")(text(manifest_text));
  if (pipeline::run_exit_code(outcome) == 0) return manifest;

  const pipeline::RunSummary& s = outcome.summary;
  std::string lines;
  py::list failures;
  for (const pipeline::ClipFailure& f : s.failures) {
    const std::string line = core::format_error(f.error);
    failures.append(text(line));
    lines += line + "\n";
  }
  lines += std::to_string(s.failed) + " of " + std::to_string(s.clips) + " clips failed, " + std::to_string(s.not_run) +
           " not run; " + s.out_dir + "/manifest.json lists them";
  const core::Error first = s.failures.empty() ? core::make_error(core::ErrorCode::Internal, path, 0, 0, lines)
                                               : s.failures.front().error;
  py::dict extra;
  extra["manifest"] = manifest;
  extra["failures"] = failures;
  raise_object(make_error_object(first, "RunError", extra, lines));
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("run", &run, py::arg("config"), py::kw_only(), py::arg("input") = py::none(), py::arg("out") = py::none(),
        py::arg("threads") = py::none(), R"doc(
Runs `footfall run CONFIG` (docs/pipeline.md) and returns its manifest: the parsed
OUT/manifest.json, a dict listing every clip and output.

Overrides, as the command's flags: input (a list of folders, replacing inputs.roots),
out (replacing outputs.dir), threads (replacing run.threads; 0 = all hardware threads).
Relative paths given here resolve against the working directory; those in the config
against the config's folder.

Raises footfall.Error (code 'config') when the config is invalid: nothing is run or
written. Raises footfall.RunError when the run finished but some clips failed; its
manifest attribute holds the manifest, which lists them. Runs without the GIL.
)doc");
}

}  // namespace footfall::python
