// Housekeeping of `footfall run`'s output folder, so that manifest.json stays the truth
// about the tree: the temporary files of interrupted runs go, and so do the outputs an
// earlier manifest listed that the new one does not. Nothing is ever removed that Footfall
// did not write: only files an earlier manifest lists (and only while they still hold the
// bytes it recorded), and temporary files of Footfall's exact naming.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace footfall::pipeline {

// The names of the files `footfall run` writes: at the top of OUT (with the humanml3d
// artefact's folder), and in clip folders (OUT/<id>/clip.json,
// OUT/<id>/<target>/<method>/<artefact>).
inline constexpr std::string_view kHumanMl3dFolder = "humanml3d";  // OUT/humanml3d/
inline constexpr std::array<std::string_view, 5> kCorpusFileNames{"manifest.json", "summary.csv", "report.md",
                                                                  "run-log.json", kHumanMl3dFolder};
inline constexpr std::array<std::string_view, 6> kClipFileNames{"clip.json", "motion.exr", "trajectory.exr",
                                                                "retargeted.bvh", "stats.json", "motion.npz"};

// Removes the temporary files interrupted runs left under out_dir: regular files named the
// way io::temp_path_beside names them ("motion.exr.tmp-123") whose final name is one of the
// names above, or that lie under OUT/humanml3d/. Symbolic links are not followed and the folders in skip (input roots that lie
// inside OUT) are not entered. Returns how many files were removed. Never throws.
int remove_temp_files(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& skip);

// A relative '/'-separated path that stays inside the folder it is relative to: not empty
// or absolute, no backslash, no empty, '.' or '..' component.
bool stays_inside(std::string_view path);

// Every folder on the way from dir to rel's file (rel: stays_inside) is a real folder, not
// a symbolic link, and the file itself a regular file. missing_ok: the file, and folders on
// the way, may also not exist yet (a write there creates them inside dir).
bool reached_without_links(const std::filesystem::path& dir, std::string_view rel, bool missing_ok = false);

// One file a manifest says Footfall wrote.
struct ListedFile {
  std::string path;     // relative to OUT, '/' separated
  std::string sha256;   // as recorded; "" for a clip.json (its content identifies it)
  std::string clip_id;
};

// The files manifest_text (a manifest.json's content) lists: every clip's outputs[] with
// their sha256, <id>/clip.json of every clip converted or up to date, and the stale[] files
// an earlier run kept. A path that could leave OUT (absolute, empty, with '.', '..' or empty
// components, or a backslash) is left out. nullopt when the text is not a Footfall manifest
// (then nothing may be removed).
std::optional<std::vector<ListedFile>> listed_files(std::string_view manifest_text);

// The files of previous that current does not list (ignoring case: on a case-insensitive
// file system "Walk/x" and "walk/x" are one file) and that still hold what Footfall wrote:
// a regular file reached from out_dir through no symbolic link, with the recorded SHA-256
// (a clip.json: a JSON object whose id is its clip's). *changed (optional) gets the paths of
// those that are there but changed since. Sorted by path. Never throws.
std::vector<ListedFile> stale_files(const std::filesystem::path& out_dir, const std::vector<ListedFile>& previous,
                                    const std::vector<ListedFile>& current,
                                    std::vector<std::string>* changed = nullptr);

struct StaleRemoval {
  int files = 0;                  // stale outputs removed
  int folders = 0;                // folders removed because that left them empty
  std::vector<std::string> kept;  // stale paths left in place: changed since Footfall wrote them
};

// Removes the stale_files, then the folders that this left empty, up to out_dir (which
// stays). Nothing else is touched. Never throws.
StaleRemoval remove_stale_outputs(const std::filesystem::path& out_dir, const std::vector<ListedFile>& previous,
                                  const std::vector<ListedFile>& current);

}  // namespace footfall::pipeline
