#include "pipeline/scan.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/ascii.h"
#include "core/raw_clip.h"
#include "core/schema.h"
#include "io/clip_source.h"
#include "io/file_bytes.h"
#include "io/hash.h"
#include "pipeline/output_tree.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

// A directory as the file system knows it, whatever path reached it.
struct DirId {
  dev_t dev = 0;
  ino_t ino = 0;
  auto operator<=>(const DirId&) const = default;
};

std::optional<DirId> dir_id(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return std::nullopt;
  return DirId{st.st_dev, st.st_ino};
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

ConfigError config_error(const RunConfig& cfg, const std::string& key, std::string message) {
  const auto it = cfg.source.key_marks.find(key);
  const SourceMark m = it == cfg.source.key_marks.end() ? SourceMark{} : it->second;
  return {key, m.line, m.column, std::move(message)};
}

// A file some ClipSource reads (by extension, ignoring case), of a format the config enables.
bool format_enabled(const InputsConfig& in, std::string_view rel) {
  const io::ClipSource* source = io::clip_source_for(rel);
  return source && std::find(in.formats.begin(), in.formats.end(), source->format()) != in.formats.end();
}

// Another run's output folder: it holds a manifest.json that Footfall wrote.
bool holds_footfall_manifest(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "manifest.json", ec)) return false;
  auto text = io::read_file_bytes((dir / "manifest.json").string(), std::uint64_t{1} << 30);
  if (!text.ok()) return false;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  return j.is_object() && j.contains("footfall_version") && j.contains("config_fingerprint") && j.contains("clips");
}

// The walk of one root (see the header): real folders first, then linked ones, each
// directory once. Files are reported with their path relative to the root.
class RootWalk {
 public:
  RootWalk(const fs::path& root, std::optional<DirId> out) : root_(root), out_(out) {}

  // false: a folder could not be read (*error says which and why).
  bool run(std::vector<std::string>* files, std::string* error) {
    files_ = files;
    if (auto id = dir_id(root_)) visited_.insert(*id);
    if (!list(root_, "", error)) return false;
    // Folders reached through links, in the order the walk met them (deterministic: every
    // listing is sorted); each may add more.
    for (std::size_t i = 0; i < linked_.size(); ++i) {
      const auto [path, rel] = linked_[i];  // a copy: list() may add to linked_
      if (enter(path) && !list(path, rel + "/", error)) return false;
    }
    return true;
  }

 private:
  // Whether a directory is new and not the output folder; marks it visited.
  bool enter(const fs::path& dir) {
    const std::optional<DirId> id = dir_id(dir);
    if (!id || (out_ && *id == *out_) || !visited_.insert(*id).second) return false;
    return !holds_footfall_manifest(dir);
  }

  bool list(const fs::path& dir, const std::string& rel_prefix, std::string* error) {
    std::vector<fs::directory_entry> entries;
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    for (; !ec && it != fs::directory_iterator(); it.increment(ec)) entries.push_back(*it);
    if (ec) {
      *error = "cannot read folder " + dir.string() + ": " + ec.message();
      return false;
    }
    std::sort(entries.begin(), entries.end(), [](const fs::directory_entry& a, const fs::directory_entry& b) {
      return a.path().filename().native() < b.path().filename().native();
    });
    for (const fs::directory_entry& e : entries) {
      const std::string rel = rel_prefix + e.path().filename().string();
      const fs::file_status own = e.symlink_status(ec);
      if (ec) continue;  // vanished since the listing
      if (fs::is_symlink(own)) {
        const fs::file_status target = e.status(ec);
        if (ec) continue;  // dangling
        if (fs::is_directory(target)) {
          linked_.emplace_back(e.path(), rel);
        } else if (fs::is_regular_file(target)) {
          files_->push_back(rel);
        }
      } else if (fs::is_directory(own)) {
        if (enter(e.path()) && !list(e.path(), rel + "/", error)) return false;
      } else if (fs::is_regular_file(own)) {
        files_->push_back(rel);
      }
    }
    return true;
  }

  fs::path root_;
  std::optional<DirId> out_;
  std::set<DirId> visited_;
  std::vector<std::pair<fs::path, std::string>> linked_;
  std::vector<std::string>* files_ = nullptr;
};

// Root prefixes for ids (step 1): the folder name, or as many trailing folders as make the
// prefix distinct from every other root's.
std::vector<std::string> root_prefixes(const std::vector<InputRoot>& roots) {
  std::vector<std::vector<std::string>> parts;  // components, last first
  for (const InputRoot& r : roots) {
    std::vector<std::string> c;
    for (const fs::path& p : fs::path(r.path).lexically_normal()) {
      if (!p.empty() && p != "/") c.push_back(p.string());
    }
    std::reverse(c.begin(), c.end());
    parts.push_back(std::move(c));
  }
  const auto prefix = [&](std::size_t i, std::size_t k) {
    std::string s;
    for (std::size_t n = std::min(k, parts[i].size()); n > 0; --n) s += (s.empty() ? "" : "/") + parts[i][n - 1];
    return s;
  };
  std::vector<std::string> out;
  if (roots.size() < 2) return std::vector<std::string>(roots.size());
  for (std::size_t i = 0; i < roots.size(); ++i) {
    std::size_t k = 1;
    for (; k < parts[i].size(); ++k) {
      bool distinct = true;
      for (std::size_t j = 0; j < roots.size() && distinct; ++j) distinct = j == i || prefix(i, k) != prefix(j, k);
      if (distinct) break;
    }
    out.push_back(prefix(i, k));
  }
  return out;
}

// Length of the valid UTF-8 sequence at s[i], or 0 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xC0) == 0x80; };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (!cont(1) || !cont(2)) return 0;
    if ((c == 0xE0 && b(1) < 0xA0) || (c == 0xED && b(1) > 0x9F)) return 0;
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (!cont(1) || !cont(2) || !cont(3)) return 0;
    if ((c == 0xF0 && b(1) < 0x90) || (c == 0xF4 && b(1) > 0x8F)) return 0;
    return 4;
  }
  return 0;
}

// Step 2 for one component. *changed is set when the result differs from the input.
std::string safe_component(std::string_view c, bool top, bool* changed) {
  std::string out;
  for (std::size_t i = 0; i < c.size();) {
    const std::size_t n = utf8_length(c, i);
    const unsigned char ch = static_cast<unsigned char>(c[i]);
    if (n == 0 || ch < 0x20 || ch == 0x7F || std::string_view("\\:*?\"<>|").find(c[i]) != std::string_view::npos) {
      out += '_';
      i += n == 0 ? 1 : n;
    } else {
      out.append(c.substr(i, n));
      i += n;
    }
  }
  if (out.find_first_not_of('.') == std::string::npos) out = std::string(std::max<std::size_t>(out.size(), 1), '_');
  const auto named = [&](const auto& names) {
    return std::any_of(names.begin(), names.end(), [&](std::string_view n) { return core::equals_ignore_case(out, n); });
  };
  if (named(kClipFileNames) || (top && named(kCorpusFileNames))) out += '_';
  if (out != c) *changed = true;
  return out;
}

struct Candidate {
  ClipTask task;
  std::string source_name;  // "<root prefix>/<relative path>", the hash's input
  bool changed = false;     // step 2 altered the id
};

}  // namespace

ScanResult scan_inputs(const RunConfig& cfg, const std::vector<std::string>& only) {
  ScanResult result;
  const auto& roots = cfg.inputs.roots;
  const std::optional<DirId> out = dir_id(cfg.outputs.dir);
  std::vector<std::optional<DirId>> root_ids;
  for (std::size_t r = 0; r < roots.size(); ++r) {
    root_ids.push_back(dir_id(roots[r].path));
    const std::string key = "inputs.roots[" + std::to_string(r) + "]";
    if (out && root_ids[r] == out) {
      result.errors.push_back(config_error(cfg, "outputs.dir", "the output folder " + cfg.outputs.dir +
                                                                   " is the input folder " + key +
                                                                   "; choose another output folder"));
    }
    for (std::size_t q = 0; q < r; ++q) {
      if (root_ids[r] && root_ids[q] == root_ids[r]) {
        result.errors.push_back(config_error(cfg, key, "the input folder " + roots[r].path + " is listed twice (also inputs.roots[" +
                                                           std::to_string(q) + "])"));
      }
    }
  }
  if (!result.errors.empty()) return result;

  const std::vector<std::string>& globs = cfg.inputs.globs;  // glob_match ignores ASCII case
  const std::vector<std::string> prefixes = root_prefixes(roots);

  std::vector<Candidate> found;
  for (std::size_t r = 0; r < roots.size(); ++r) {
    std::vector<std::string> files;
    std::string error;
    if (!RootWalk(roots[r].path, out).run(&files, &error)) {
      result.errors.push_back(config_error(cfg, "inputs.roots[" + std::to_string(r) + "]", error));
      continue;
    }
    for (const std::string& rel : files) {
      if (!format_enabled(cfg.inputs, rel)) continue;
      if (!std::any_of(globs.begin(), globs.end(), [&](const std::string& g) { return glob_match(g, rel); })) continue;
      Candidate c;
      c.task.path = (fs::path(roots[r].path) / rel).lexically_normal().string();
      c.task.rel_path = rel;
      c.task.root_index = r;
      c.source_name = prefixes[r].empty() ? rel : prefixes[r] + "/" + rel;
      // Step 1: without the extension (from the last '.' of the file name, as
      // io::clip_source_for reads it).
      const std::string stem = c.source_name.substr(0, c.source_name.find_last_of('.'));
      // Step 2, per component.
      std::string id;
      std::size_t start = 0;
      while (true) {
        const std::size_t slash = stem.find('/', start);
        const std::string_view comp = std::string_view(stem).substr(start, slash == std::string::npos ? std::string::npos : slash - start);
        id += (id.empty() ? "" : "/") + safe_component(comp, start == 0, &c.changed);
        if (slash == std::string::npos) break;
        start = slash + 1;
      }
      c.task.id = std::move(id);
      found.push_back(std::move(c));
    }
  }
  if (!result.errors.empty()) return result;

  // Step 3. Files that share an id (ignoring case), in precedence order.
  std::map<std::string, std::vector<Candidate*>> by_id;
  for (Candidate& c : found) by_id[core::ascii_lowercase(c.task.id)].push_back(&c);
  for (auto& [key, group] : by_id) {
    if (group.size() < 2) continue;
    std::sort(group.begin(), group.end(), [](const Candidate* a, const Candidate* b) {
      return std::tie(a->changed, a->task.root_index, a->task.rel_path) <
             std::tie(b->changed, b->task.root_index, b->task.rel_path);
    });
    for (std::size_t k = 1; k < group.size(); ++k) {
      group[k]->task.id += "~" + io::sha256_hex(group[k]->source_name).substr(0, 8);
    }
  }
  std::map<std::string, const Candidate*> owner;
  for (const Candidate& c : found) {
    const auto [it, fresh] = owner.emplace(core::ascii_lowercase(c.task.id), &c);
    if (!fresh) {
      result.errors.push_back(config_error(cfg, "inputs.roots", "two input files would get the clip id '" + c.task.id +
                                                                    "': " + it->second->task.path + " and " +
                                                                    c.task.path + "; rename one of them"));
    }
  }
  if (!result.errors.empty()) return result;

  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) { return a.task.id < b.task.id; });

  if (found.empty()) {
    std::vector<std::string> root_paths, formats;
    for (const InputRoot& r : roots) root_paths.push_back(r.path);
    for (core::SourceFormat f : cfg.inputs.formats)
      formats.push_back(std::string(core::enum_name<core::SourceFormat>(core::kSourceFormatNames, f)));
    result.errors.push_back(config_error(cfg, "inputs.globs", "no input file matched: roots " + joined(root_paths) +
                                                                  "; globs " + joined(cfg.inputs.globs) + "; formats " +
                                                                  joined(formats)));
    return result;
  }

  // --only: a selection within the corpus.
  std::set<std::size_t> selected;
  if (!only.empty()) {
    std::map<std::string, std::size_t> by_file;
    std::error_code ec;
    for (std::size_t i = 0; i < found.size(); ++i) {
      const fs::path canonical = fs::canonical(found[i].task.path, ec);
      if (!ec) by_file.emplace(canonical.string(), i);
    }
    for (const std::string& o : only) {
      const fs::path canonical = fs::canonical(o, ec);
      const auto it = ec ? by_file.end() : by_file.find(canonical.string());
      if (it != by_file.end()) {
        selected.insert(it->second);
        continue;
      }
      bool under_root = false;
      for (const InputRoot& r : roots) {
        const fs::path root = fs::canonical(r.path, ec);
        const std::string rel = ec ? std::string("..") : canonical.lexically_relative(root).generic_string();
        under_root |= !rel.empty() && !rel.starts_with("..");
      }
      std::vector<std::string> root_paths;
      for (const InputRoot& r : roots) root_paths.push_back(r.path);
      result.errors.push_back(config_error(
          cfg, "--only",
          under_root ? o + " is not a clip of the corpus: it matches no glob of inputs.globs (" + joined(cfg.inputs.globs) +
                           ") with an enabled format, or lies in a skipped folder"
                     : o + " lies under no input root (" + joined(root_paths) + ")"));
    }
    if (!result.errors.empty()) return result;
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (!only.empty() && !selected.count(i)) continue;
    ClipTask t = std::move(found[i].task);
    t.index = static_cast<int>(result.tasks.size());
    result.tasks.push_back(std::move(t));
  }
  return result;
}

}  // namespace footfall::pipeline
