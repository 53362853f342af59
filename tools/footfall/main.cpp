// footfall: converts motion-capture libraries into retargeted, training-ready data.
#include <malloc.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "tools/footfall/command.h"

namespace footfall::cli {
std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}
}  // namespace footfall::cli

int main(int argc, char** argv) {
  // Blocks of 1 MiB and more (whole-clip arrays, encoded EXR files) are mapped and go back
  // to the system when freed. A fixed threshold also stops glibc from raising it after the
  // first large free, after which such blocks would come from the heap and fragment it: a
  // run's peak memory would then grow with the corpus instead of staying at what the clips
  // in flight need (docs/benchmarks.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  using footfall::cli::commands;
  CLI::App app{"footfall: lower-limb-vector retargeting of whole motion-capture libraries"};
  app.set_version_flag("--version", std::string("footfall ") + FOOTFALL_VERSION);
  app.require_subcommand(1);
  auto& list = commands();
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, footfall::cli::RunFn> runners;
  for (const auto& c : list) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners[sub] = c.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // usage errors exit 2
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::cerr << "footfall: internal error: " << e.what() << "\n";
        return 3;
      }
    }
  }
  return 2;
}
