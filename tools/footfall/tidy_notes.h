// What `run` and `merge` print about the housekeeping of their output folder
// (pipeline/output_tree.h): stale outputs kept, and what was removed.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace footfall::cli {

// One line per stale output left in place because it changed since Footfall wrote it.
inline void print_stale_kept(const std::string& command, const std::string& out_dir,
                             const std::vector<std::string>& kept) {
  for (const std::string& path : kept)
    std::cerr << fmt::format("footfall {}: kept {}/{}: the previous manifest listed it, but it changed since\n", command,
                             out_dir, path);
}

// "; removed N stale outputs; removed M temporary files", leaving out the parts that are 0.
inline std::string tidied_note(int stale_removed, int temp_removed) {
  std::string note;
  if (stale_removed > 0) note += fmt::format("; removed {} stale outputs", stale_removed);
  if (temp_removed > 0) note += fmt::format("; removed {} temporary files", temp_removed);
  return note;
}

}  // namespace footfall::cli
