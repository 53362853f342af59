#include "pipeline/output_tree.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <set>

#include <nlohmann/json.hpp>

#include "core/ascii.h"
#include "io/file_bytes.h"
#include "io/hash.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

bool footfall_file_name(std::string_view name) {
  const auto in = [&](const auto& names) { return std::find(names.begin(), names.end(), name) != names.end(); };
  return in(kCorpusFileNames) || in(kClipFileNames);
}

// Under OUT/humanml3d/ (the humanml3d artefact's folder), where every file is Footfall's.
bool in_artefact_folder(const fs::path& out_dir, const fs::path& file) {
  const fs::path rel = file.lexically_relative(out_dir);
  return !rel.empty() && rel.begin()->string() == kHumanMl3dFolder;
}

}  // namespace

bool stays_inside(std::string_view path) {
  if (path.empty() || path.front() == '/' || path.find('\\') != std::string_view::npos) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string_view c = path.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
    if (c.empty() || c == "." || c == "..") return false;
    if (slash == std::string_view::npos) return true;
    start = slash + 1;
  }
}

bool reached_without_links(const fs::path& out_dir, std::string_view rel, bool missing_ok) {
  fs::path p = out_dir;
  const fs::path r{std::string(rel)};
  for (auto it = r.begin(); it != r.end(); ++it) {
    p /= *it;
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) return missing_ok && errno == ENOENT;
    const bool last = std::next(it) == r.end();
    if (last ? !S_ISREG(st.st_mode) : !S_ISDIR(st.st_mode)) return false;
  }
  return true;
}

namespace {

// Whether the file still holds what Footfall wrote there.
bool still_footfalls(const fs::path& file, const ListedFile& listed) {
  auto bytes = io::read_file_bytes(file.string());
  if (!bytes.ok()) return false;
  if (!listed.sha256.empty()) return io::sha256_hex(*bytes) == listed.sha256;
  const json j = json::parse(*bytes, nullptr, false);
  return j.is_object() && j.contains("id") && j["id"].is_string() && j["id"].get<std::string>() == listed.clip_id;
}

}  // namespace

int remove_temp_files(const fs::path& out_dir, const std::vector<fs::path>& skip) {
  int removed = 0;
  try {
    std::error_code ec;
    fs::recursive_directory_iterator it(out_dir, fs::directory_options::skip_permission_denied, ec), end;
    for (; !ec && it != end; it.increment(ec)) {
      const fs::file_status st = it->symlink_status(ec);
      if (ec) {
        ec.clear();
        continue;
      }
      if (fs::is_directory(st)) {
        const bool skipped = std::any_of(skip.begin(), skip.end(), [&](const fs::path& s) {
          std::error_code e;
          return fs::equivalent(it->path(), s, e);
        });
        if (skipped) it.disable_recursion_pending();
        continue;
      }
      if (!fs::is_regular_file(st)) continue;
      const std::optional<std::string> target = io::temp_file_target(it->path().filename().string());
      if (target && (footfall_file_name(*target) || in_artefact_folder(out_dir, it->path())) &&
          ::unlink(it->path().c_str()) == 0) {
        ++removed;
      }
    }
  } catch (...) {
    // Housekeeping is best effort: a leftover temporary file is harmless.
  }
  return removed;
}

std::optional<std::vector<ListedFile>> listed_files(std::string_view manifest_text) {
  const json m = json::parse(manifest_text, nullptr, false);
  if (!m.is_object() || !m.contains("clips") || !m["clips"].is_array() || !m.contains("footfall_version")) {
    return std::nullopt;
  }
  std::vector<ListedFile> out;
  // {path, sha256} entries of outputs[] and stale[]; an empty hash is allowed for clip.json.
  const auto add = [&](const json& o, const std::string& id) {
    if (!o.is_object() || !o.contains("path") || !o["path"].is_string() || !o.contains("sha256") ||
        !o["sha256"].is_string()) {
      return;
    }
    const std::string path = o["path"];
    const std::string sha = o["sha256"];
    const bool clip_json = fs::path(path).filename() == "clip.json";
    if (stays_inside(path) && (!sha.empty() || clip_json)) out.push_back({path, sha, id});
  };
  for (const json& c : m["clips"]) {
    if (!c.is_object() || !c.contains("id") || !c["id"].is_string()) continue;
    const std::string id = c["id"];
    if (c.contains("outputs") && c["outputs"].is_array()) {
      for (const json& o : c["outputs"]) add(o, id);
    }
    const std::string status = c.contains("status") && c["status"].is_string() ? c["status"].get<std::string>() : "";
    if ((status == "converted" || status.starts_with("skipped")) && stays_inside(id)) {
      out.push_back({id + "/clip.json", "", id});
    }
  }
  if (m.contains("stale") && m["stale"].is_array()) {
    for (const json& o : m["stale"]) {
      if (o.is_object() && o.contains("clip") && o["clip"].is_string()) add(o, o["clip"]);
    }
  }
  return out;
}

std::vector<ListedFile> stale_files(const fs::path& out_dir, const std::vector<ListedFile>& previous,
                                    const std::vector<ListedFile>& current, std::vector<std::string>* changed) {
  std::vector<ListedFile> out;
  try {
    std::set<std::string> keep;
    for (const ListedFile& f : current) keep.insert(core::ascii_lowercase(f.path));
    std::set<std::string> seen;
    for (const ListedFile& f : previous) {
      if (keep.count(core::ascii_lowercase(f.path)) || !seen.insert(f.path).second) continue;
      if (!stays_inside(f.path) || !reached_without_links(out_dir, f.path)) continue;
      if (still_footfalls(out_dir / f.path, f)) {
        out.push_back(f);
      } else if (changed) {
        changed->push_back(f.path);
      }
    }
  } catch (...) {
    // Best effort: a file not listed here is neither removed nor tracked.
  }
  std::sort(out.begin(), out.end(), [](const ListedFile& a, const ListedFile& b) { return a.path < b.path; });
  return out;
}

StaleRemoval remove_stale_outputs(const fs::path& out_dir, const std::vector<ListedFile>& previous,
                                  const std::vector<ListedFile>& current) {
  StaleRemoval result;
  try {
    std::set<fs::path> emptied;
    for (const ListedFile& f : stale_files(out_dir, previous, current, &result.kept)) {
      if (::unlink((out_dir / f.path).c_str()) != 0) continue;
      ++result.files;
      for (fs::path d = fs::path(f.path).parent_path(); !d.empty(); d = d.parent_path()) emptied.insert(d);
    }
    // Deepest first; rmdir removes a folder only when it is empty.
    std::vector<fs::path> folders(emptied.begin(), emptied.end());
    std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
      const auto depth = [](const fs::path& p) { return std::distance(p.begin(), p.end()); };
      return depth(a) != depth(b) ? depth(a) > depth(b) : a < b;
    });
    for (const fs::path& d : folders) {
      if (::rmdir((out_dir / d).c_str()) == 0) ++result.folders;
    }
  } catch (...) {
    // Best effort: what could not be removed stays, and the next full run tries again.
  }
  return result;
}

}  // namespace footfall::pipeline
