// The scan of `footfall run`: which files under the input roots are clips, and their ids.
//
// Files. Under each root, every regular file (or symbolic link to one) that a ClipSource
// reads (io/clip_source.h, by extension) of a format in inputs.formats, and whose path
// relative to the root matches one of inputs.globs. Extensions and globs match ignoring
// ASCII case: WALK.BVH is a clip. Directory symbolic links are followed, but no directory
// is entered twice (a directory is its device and inode): a link loop ends there, and a
// link to a folder already scanned adds nothing. Real folders are scanned before linked
// ones, so a clip reachable both ways keeps its path without the link. The output folder
// and everything under it are skipped, and so is any folder holding another run's
// manifest.json (another output folder).
//
// Clip ids, unique, stable and safe to use as a folder under OUT:
//  1. The path relative to the root, '/' separated, without its extension; with several
//     roots, prefixed by the root's folder name, or by as many of its parent folders as
//     make the prefixes of roots with the same folder name distinct (a/data, b/data).
//  2. Each '/'-separated component is made safe, deterministically: control characters,
//     \ : * ? " < > | and bytes that are not UTF-8 become '_'; a component of dots only
//     ("." or "..", from files named "..bvh" or "...bvh") has each dot replaced by '_';
//     a component that is the name of a file Footfall writes in a clip folder (clip.json,
//     motion.exr, ...) or, at the top, in OUT (manifest.json, ...), ignoring case, gets a
//     trailing '_'. So an id never climbs out of OUT nor lands on a file of Footfall's.
//  3. Ids are unique ignoring ASCII case (the tree survives a case-insensitive file
//     system). Of the files that give one id, the first by (needed no change in step 2,
//     root order, relative path) keeps it; each other gets "~" and the first 8 hex digits
//     of the SHA-256 of its own "<root prefix>/<relative path>": a suffix that depends on
//     that file's name alone, never on scan order. Adding files changes no other clip's id,
//     unless the new file takes precedence for an id already given. An id that is still
//     taken after that is an error naming both files.
// --only selects among the whole corpus after ids are given, so a clip's id is the same in
// a full run and in a re-run of that clip alone.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/config.h"

namespace footfall::pipeline {

struct ClipTask {
  int index = 0;            // position in id order among the clips to run
  std::string id;
  std::string path;         // absolute input file
  std::string rel_path;     // relative to its root, '/' separated
  std::size_t root_index = 0;
};

struct ScanResult {
  std::vector<ClipTask> tasks;      // sorted by id
  std::vector<ConfigError> errors;  // non-empty: the run must not start (tasks is empty)
};

// Scans cfg.inputs.roots (existing folders: check_paths) skipping cfg.outputs.dir. only:
// files to run (absolute, or relative to the working directory); empty = every clip.
// Errors: an output folder that is an input root; a folder that cannot be read; two files
// with one id (step 3); an --only file that is not a clip of the corpus (under no root, or
// not matching the globs and formats); no clip at all (naming the roots, globs, formats).
ScanResult scan_inputs(const RunConfig& cfg, const std::vector<std::string>& only);

}  // namespace footfall::pipeline
