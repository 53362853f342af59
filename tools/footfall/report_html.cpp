// footfall report OUT: writes OUT/report.html, the run's static report page (docs/nightly.md).
// Exit 0; 2 when OUT's manifest.json or summary.csv is missing or unreadable, or the write fails.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "pipeline/nightly.h"
#include "tools/footfall/command.h"

namespace footfall::cli {
namespace {

int run_report(const std::string& out) {
  auto run = pipeline::load_run_records(out);
  if (!run.ok()) {
    std::cerr << "footfall report: " << core::format_error(run.error()) << "\n";
    return 2;
  }
  const core::Status s = pipeline::write_report_html(out, *run, nullptr);
  if (!s.ok()) {
    std::cerr << "footfall report: " << core::format_error(s.error()) << "\n";
    return 2;
  }
  std::cout << "wrote " << (std::filesystem::path(out) / "report.html").string() << "\n";
  return 0;
}

}  // namespace

static const Registrar kReport{"report", "Write OUT/report.html, a static page of a run's results",
                               [](CLI::App& sub) -> RunFn {
                                 auto out = std::make_shared<std::string>();
                                 sub.add_option("out", *out, "The run's output folder")->required();
                                 return [out]() -> int { return run_report(*out); };
                               }};

}  // namespace footfall::cli
