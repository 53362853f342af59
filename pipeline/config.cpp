// The config's public functions other than validation (pipeline/config_schema*.cpp):
// loading files, command-line overrides, path checks, layered clip settings, globs,
// target names and the fingerprint.
#include "pipeline/config.h"

#include <algorithm>
#include <cassert>
#include <filesystem>
#include <span>
#include <utility>

#include "core/ascii.h"
#include "io/file_bytes.h"
#include "pipeline/config_reader.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

// Glob matching on '/'-separated paths (see glob_match in the header).
bool match_segment(std::string_view pat, std::string_view text) {
  // Classic wildcard match with backtracking on the last '*'.
  std::size_t p = 0, t = 0, star = std::string_view::npos, mark = 0;
  while (t < text.size()) {
    if (p < pat.size() && (pat[p] == '?' || core::ascii_lower(pat[p]) == core::ascii_lower(text[t]))) {
      ++p;
      ++t;
    } else if (p < pat.size() && pat[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t slash = s.find('/', start);
    const std::size_t end = slash == std::string_view::npos ? s.size() : slash;
    if (end > start) out.push_back(s.substr(start, end - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return out;
}

bool match_segments(std::span<const std::string_view> pat, std::span<const std::string_view> text) {
  if (pat.empty()) return text.empty();
  if (pat[0] == "**") {
    for (std::size_t skip = 0; skip <= text.size(); ++skip)
      if (match_segments(pat.subspan(1), text.subspan(skip))) return true;
    return false;
  }
  if (text.empty() || !match_segment(pat[0], text[0])) return false;
  return match_segments(pat.subspan(1), text.subspan(1));
}

void overlay(ClipSettings& base, const ClipSettings& over) {
  if (over.unit_m) base.unit_m = over.unit_m;
  if (over.up_axis) base.up_axis = over.up_axis;
  if (over.fps) base.fps = over.fps;
  for (const auto& [role, joint] : over.joint_map) base.joint_map[role] = joint;
  if (over.trim_converter_frames) base.trim_converter_frames = over.trim_converter_frames;
  if (over.translation != core::TranslationConvention::Auto) base.translation = over.translation;
  if (!over.asf_skeleton.empty()) base.asf_skeleton = over.asf_skeleton;
}

}  // namespace

std::string absolute_path(const std::string& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(p), ec);
  if (ec) abs = fs::path(p);
  return abs.lexically_normal().string();
}

std::string config_fingerprint(const RunConfig& config) {
  const std::string text = config_detail::canonical_yaml(config, false);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ull;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 15];
  return out;
}


LoadedConfig load_config_file(const std::string& path) {
  LoadedConfig loaded;
  auto bytes = io::read_file_bytes(path, std::uint64_t{16} << 20);
  if (!bytes) {
    loaded.config.source.path = path;
    loaded.errors.push_back({"", 0, 0, bytes.error().message});
    return loaded;
  }
  loaded.errors = validate_config_text(*bytes, path, &loaded.config);
  return loaded;
}

core::Result<RunConfig> load_config(const std::string& path) {
  LoadedConfig loaded = load_config_file(path);
  if (loaded.errors.empty()) return std::move(loaded.config);
  std::string message;
  for (const auto& e : loaded.errors) {
    if (!message.empty()) message += "; ";
    message += e.key_path.empty() ? std::string("config") : e.key_path;
    if (e.line > 0) message += " (" + std::to_string(e.line) + ":" + std::to_string(e.column) + ")";
    message += ": " + e.message;
  }
  const auto& first = loaded.errors.front();
  return core::make_error(core::ErrorCode::Config, path, first.line, first.column, std::move(message));
}

std::string format_config_errors(const std::string& path, const std::vector<ConfigError>& errors) {
  std::string out;
  for (const auto& e : errors) {
    core::Error err{core::ErrorCode::Config, path, e.line, e.column,
                    e.key_path.empty() ? e.message : e.key_path + ": " + e.message};
    out += core::format_error(err);
    out += '\n';
  }
  return out;
}

void apply_cli_overrides(RunConfig& config, const std::vector<std::string>& inputs,
                         const std::string& out_dir, std::optional<int> threads) {
  if (!inputs.empty()) {
    config.inputs.roots.clear();
    for (const auto& in : inputs) config.inputs.roots.push_back({absolute_path(in), {}});
    std::erase_if(config.source.key_marks,
                  [](const auto& kv) { return kv.first.starts_with("inputs.roots"); });
  }
  if (!out_dir.empty()) {
    config.outputs.dir = absolute_path(out_dir);
    config.source.key_marks.erase("outputs.dir");
  }
  if (threads && *threads >= 0) config.run.threads = *threads;
}

std::vector<ConfigError> check_paths(const RunConfig& config) {
  std::vector<ConfigError> errors;
  auto at = [&](const std::string& key) {
    const auto it = config.source.key_marks.find(key);
    return it == config.source.key_marks.end() ? SourceMark{} : it->second;
  };
  auto add = [&](const std::string& key, std::string message) {
    const SourceMark m = at(key);
    errors.push_back({key, m.line, m.column, std::move(message)});
  };
  std::error_code ec;
  if (config.inputs.roots.empty())
    add("inputs.roots", "no input folders: set inputs.roots or pass --input");
  for (std::size_t i = 0; i < config.inputs.roots.size(); ++i) {
    const auto& root = config.inputs.roots[i];
    const std::string key = "inputs.roots[" + std::to_string(i) + "]";
    if (!fs::is_directory(root.path, ec)) add(key, "input folder '" + root.path + "' does not exist");
    if (!root.settings.asf_skeleton.empty() && !fs::is_regular_file(root.settings.asf_skeleton, ec))
      add(key + ".asf_skeleton", "ASF skeleton '" + root.settings.asf_skeleton + "' does not exist");
  }
  if (!config.inputs.clip.asf_skeleton.empty() &&
      !fs::is_regular_file(config.inputs.clip.asf_skeleton, ec))
    add("inputs.clip.asf_skeleton",
        "ASF skeleton '" + config.inputs.clip.asf_skeleton + "' does not exist");
  for (std::size_t i = 0; i < config.inputs.files.size(); ++i) {
    const auto& s = config.inputs.files[i].settings;
    if (!s.asf_skeleton.empty() && !fs::is_regular_file(s.asf_skeleton, ec))
      add("inputs.files[" + std::to_string(i) + "].asf_skeleton",
          "ASF skeleton '" + s.asf_skeleton + "' does not exist");
  }
  for (std::size_t i = 0; i < config.retarget.targets.size(); ++i) {
    const auto& t = config.retarget.targets[i];
    if (t.kind == TargetKind::File && !fs::is_regular_file(t.file, ec))
      add("retarget.targets[" + std::to_string(i) + "].file",
          "target skeleton '" + t.file + "' does not exist");
  }
  return errors;
}

ClipSettings resolve_clip_settings(const InputsConfig& inputs, std::size_t root_index,
                                   std::string_view path_in_root) {
  assert(root_index < inputs.roots.size());
  ClipSettings s = inputs.clip;
  overlay(s, inputs.roots[root_index].settings);
  for (const auto& f : inputs.files)
    if (glob_match(f.match, path_in_root)) overlay(s, f.settings);
  return s;
}

bool glob_match(std::string_view pattern, std::string_view path) {
  const auto pat = split(pattern);
  const auto text = split(path);
  return match_segments(pat, text);
}

std::string target_name(const TargetConfig& target, std::size_t index) {
  if (!target.name.empty()) return target.name;
  switch (target.kind) {
    case TargetKind::File: return fs::path(target.file).stem().string();
    case TargetKind::Preset: return target.preset;
    case TargetKind::Segments: return "segments-" + std::to_string(index);
    case TargetKind::Sample: return "sample-" + std::to_string(index);
  }
  return "target-" + std::to_string(index);
}

std::string_view to_string(TargetKind v) {
  switch (v) {
    case TargetKind::File: return "file";
    case TargetKind::Segments: return "segments";
    case TargetKind::Preset: return "preset";
    case TargetKind::Sample: return "sample";
  }
  return "?";
}

}  // namespace footfall::pipeline
