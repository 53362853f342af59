#include "pipeline/merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/ascii.h"
#include "io/file_bytes.h"
#include "io/hash.h"
#include "io/report/corpus_files.h"
#include "pipeline/config.h"
#include "pipeline/corpus.h"
#include "pipeline/output_tree.h"
#include "pipeline/shard.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Shard {
  std::string folder;  // as given
  io::CorpusManifest manifest;
  io::ShardInfo info;  // the manifest's
  std::vector<OutcomePtr> outcomes;
  std::string run_log;  // its run-log.json; "" when it does not read
  std::string name() const { return fmt::format("{} ({}/{})", folder, info.index, info.count); }
};

std::string joined(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : std::string(separator)) + s;
  return out;
}

// A shard's folder, read; nullopt (and the reason in errors) when it is not one.
std::optional<Shard> read_shard(const std::string& folder, std::vector<std::string>& errors) {
  Shard s;
  s.folder = folder;
  const std::string manifest_path = (fs::path(folder) / "manifest.json").string();
  const auto text = io::read_file_bytes(manifest_path);
  if (!text.ok()) {
    errors.push_back(folder + ": not a shard's output folder: " + core::format_error(text.error()));
    return std::nullopt;
  }
  auto manifest = io::parse_manifest_json(*text, manifest_path);
  if (!manifest.ok()) {
    errors.push_back(core::format_error(manifest.error()));
    return std::nullopt;
  }
  if (!manifest->shard) {
    errors.push_back(manifest_path + ": not a shard's manifest (written by footfall run without --shard)");
    return std::nullopt;
  }
  const std::string csv_path = (fs::path(folder) / "summary.csv").string();
  const auto csv = io::read_file_bytes(csv_path);
  auto outcomes = csv.ok() ? outcomes_of_manifest(*manifest, *csv) : std::nullopt;
  if (!outcomes) {
    errors.push_back(csv_path + ": missing, or not the summary.csv of the manifest.json beside it");
    return std::nullopt;
  }
  s.manifest = std::move(*manifest);
  s.info = *s.manifest.shard;
  s.outcomes = std::move(*outcomes);
  const auto log = io::read_file_bytes((fs::path(folder) / "run-log.json").string());
  if (log.ok()) s.run_log = *log;
  return s;
}

// An error when the shards do not all give key one value: "the shards WHAT: A (s1, s2);
// B (s3)".
template <class Key>
bool check_same(const std::vector<Shard>& shards, const std::string& what, Key key, std::vector<std::string>& errors) {
  std::map<std::string, std::vector<std::string>> groups;
  for (const Shard& s : shards) groups[key(s)].push_back(s.name());
  if (groups.size() <= 1) return true;
  std::vector<std::string> parts;
  for (const auto& [value, names] : groups) parts.push_back(value + " (" + joined(names) + ")");
  errors.push_back("the shards " + what + ": " + joined(parts, "; "));
  return false;
}

// The shards are parts of one run: same version (this footfall's), config, shard count
// and balance, and corpus.
bool check_one_run(const std::vector<Shard>& shards, const std::string& version, std::vector<std::string>& errors) {
  bool ok = check_same(shards, "were written by different Footfall versions",
                       [](const Shard& s) { return s.manifest.footfall_version; }, errors);
  if (ok && shards.front().manifest.footfall_version != version) {
    errors.push_back(fmt::format("the shards were written by footfall {}, this is footfall {}: merge them with {}",
                                 shards.front().manifest.footfall_version, version,
                                 shards.front().manifest.footfall_version));
    ok = false;
  }
  ok &= check_same(shards, "were run with different configs (config fingerprints)",
                   [](const Shard& s) { return s.manifest.config_fingerprint; }, errors);
  ok &= check_same(shards, "were started with different config paths or --input folders", [](const Shard& s) {
    std::string v = "config " + s.manifest.config;
    if (s.info.rerun_config != s.manifest.config) v += " (given as " + s.info.rerun_config + ")";
    if (!s.info.rerun_inputs.empty()) v += ", --input " + joined(s.info.rerun_inputs, " --input ");
    return v;
  }, errors);
  ok &= check_same(shards, "list different targets or methods", [](const Shard& s) {
    std::vector<std::string> parts;
    for (const io::TargetRef& t : s.manifest.targets) parts.push_back(t.name + ": " + t.spec);
    return joined(parts, "; ") + "; methods " + joined(s.manifest.methods);
  }, errors);
  ok &= check_same(shards, "belong to different shard counts",
                   [](const Shard& s) { return "N = " + std::to_string(s.info.count); }, errors);
  ok &= check_same(shards, "were cut with different balances",
                   [](const Shard& s) { return "--balance " + s.info.balance; }, errors);
  ok &= check_same(shards, "are parts of different corpora (their scans found different clips)", [](const Shard& s) {
    return fmt::format("{} clips, ids sha256 {}", s.info.corpus_clips, s.info.corpus_sha256);
  }, errors);
  return ok;
}

// Every shard once, every clip once and in its own shard, and together the corpus.
void check_cover(const std::vector<Shard>& shards, std::vector<std::string>& errors) {
  const int count = shards.front().info.count;
  std::map<int, std::vector<std::string>> by_index;
  for (const Shard& s : shards) by_index[s.info.index].push_back(s.folder);
  std::vector<std::string> missing;
  for (int i = 0; i < count; ++i) {
    const auto it = by_index.find(i);
    if (it == by_index.end()) {
      missing.push_back(fmt::format("{}/{}", i, count));
    } else if (it->second.size() > 1) {
      errors.push_back(fmt::format("shard {}/{} is given {} times: {}", i, count, it->second.size(), joined(it->second)));
    }
  }
  for (const auto& [index, folders] : by_index) {
    if (index < 0 || index >= count) errors.push_back(fmt::format("{}: shard {}/{} does not exist", joined(folders), index, count));
  }
  if (!missing.empty()) {
    std::vector<std::string> given;
    for (const Shard& s : shards) given.push_back(s.name());
    errors.push_back(fmt::format("shards missing: {} (a merge needs all {}; given: {})", joined(missing), count,
                                 joined(given)));
  }
  std::map<std::string, const Shard*> owner;  // lower-case id: ids are unique ignoring case
  std::vector<std::string> ids;
  for (const Shard& s : shards) {
    for (const io::ClipEntry& e : s.manifest.clips) {
      const auto [it, fresh] = owner.emplace(core::ascii_lowercase(e.id), &s);
      if (!fresh) {
        errors.push_back(fmt::format("clip {} is in two shards: {} and {}", e.id, it->second->name(), s.name()));
        continue;
      }
      ids.push_back(e.id);
      if (s.info.balance == "id" && shard_of_id(e.id, count) != s.info.index) {
        errors.push_back(fmt::format("{}: clip {} belongs to shard {}/{} by its id's hash", s.name(), e.id,
                                     shard_of_id(e.id, count), count));
      }
      std::vector<std::string> paths{e.id + "/clip.json"};
      for (const io::OutputFile& o : e.outputs) paths.push_back(o.path);
      for (const std::string& p : paths) {
        if (!stays_inside(p)) {
          errors.push_back(fmt::format("{}/manifest.json: clip {} lists '{}', a path that leaves the folder", s.folder,
                                       e.id, p));
        }
      }
    }
  }
  if (!errors.empty()) return;
  const io::ShardInfo& info = shards.front().info;
  if (static_cast<int>(ids.size()) != info.corpus_clips || corpus_digest(ids) != info.corpus_sha256) {
    errors.push_back(fmt::format("the shards list {} clips, not the {} clips of the corpus they were cut from: a "
                                 "shard's manifest.json lists clips its run did not convert",
                                 ids.size(), info.corpus_clips));
  }
}

// Whether a is b or lies inside it.
bool within(const fs::path& a, const fs::path& b) {
  return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).second == b.end();
}

void check_out(const std::string& out, const std::vector<Shard>& shards, std::vector<std::string>& errors) {
  std::error_code ec;
  const fs::path o = fs::weakly_canonical(out, ec);
  if (ec) {
    errors.push_back(out + ": cannot resolve: " + ec.message());
    return;
  }
  for (const Shard& s : shards) {
    const fs::path f = fs::weakly_canonical(s.folder, ec);
    if (ec) {
      errors.push_back(s.folder + ": cannot resolve: " + ec.message());
    } else if (within(o, f)) {
      errors.push_back(fmt::format("{}: the merged folder would be in shard folder {}: give it a folder of its own", out,
                                   s.folder));
    } else if (within(f, o)) {
      errors.push_back(fmt::format("{}: shard folder {} lies inside the merged folder: give it a folder of its own",
                                   out, s.folder));
    }
  }
}

enum class Copied { Written, Unchanged, Failed };

// One listed file of a shard copied to out under the same path, checked on the way.
// sha256 "" = a clip.json, which must name clip.
Copied copy_listed(const Shard& s, const fs::path& out, const std::string& rel, const std::string& sha256,
                   const std::string& clip, std::vector<core::Error>& errors) {
  const std::string src = (fs::path(s.folder) / rel).string();
  const auto fail = [&](const std::string& file, const std::string& message) {
    errors.push_back(core::make_error(core::ErrorCode::Io, file, 0, 0, message));
    return Copied::Failed;
  };
  if (!reached_without_links(s.folder, rel)) {
    return fail(src, "listed by " + s.folder + "/manifest.json, but not a regular file reached without symbolic links");
  }
  const auto bytes = io::read_file_bytes(src);
  if (!bytes.ok()) return fail(src, bytes.error().message);
  if (sha256.empty()) {
    const auto entry = io::parse_clip_entry_json(*bytes, src);
    if (!entry.ok() || entry->id != clip) return fail(src, "not the clip.json of clip " + clip);
  } else if (io::sha256_hex(*bytes) != sha256) {
    return fail(src, "changed since the shard wrote it: its SHA-256 is not the one " + s.folder +
                         "/manifest.json records");
  }
  const fs::path dst = out / rel;
  if (!reached_without_links(out, rel, /*missing_ok=*/true)) {
    return fail(dst.string(), "a symbolic link, folder, device or FIFO is there or on the way: not replaced");
  }
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(dst, ec)) && fs::file_size(dst, ec) == bytes->size()) {
    const auto old = io::read_file_bytes(dst.string());
    if (old.ok() && *old == *bytes) return Copied::Unchanged;
  }
  const core::Status st = io::write_file_atomic(dst.string(), *bytes);
  if (!st.ok()) {
    errors.push_back(st.error());
    return Copied::Failed;
  }
  return Copied::Written;
}

MergeOutcome merge(const MergeRequest& req) {
  const auto t0 = Clock::now();
  MergeOutcome outcome;
  outcome.out_dir = absolute_path(req.out);
  if (req.shards.empty()) {
    outcome.errors.push_back("no shard folders given");
    return outcome;
  }
  std::vector<Shard> shards;
  for (const std::string& folder : req.shards) {
    if (auto s = read_shard(folder, outcome.errors)) shards.push_back(std::move(*s));
  }
  if (!outcome.errors.empty()) return outcome;
  if (!check_one_run(shards, req.footfall_version, outcome.errors)) return outcome;
  check_cover(shards, outcome.errors);
  check_out(req.out, shards, outcome.errors);
  if (!outcome.errors.empty()) return outcome;

  // The corpus: every shard's clips in id order, with the header of shard 0.
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.info.index < b.info.index; });
  std::vector<std::pair<const Shard*, OutcomePtr>> clips;
  for (const Shard& s : shards) {
    for (const OutcomePtr& o : s.outcomes) clips.emplace_back(&s, o);
  }
  std::sort(clips.begin(), clips.end(), [](const auto& a, const auto& b) { return a.second->task.id < b.second->task.id; });
  std::vector<OutcomePtr> outcomes;
  std::vector<io::ClipEntry> entries;
  for (const auto& [shard, o] : clips) {
    outcomes.push_back(o);
    entries.push_back(o->entry);
  }
  const Shard& first = shards.front();
  const CorpusHeader header{first.manifest.footfall_version, first.manifest.config, first.manifest.config_fingerprint,
                            first.manifest.targets,          first.manifest.methods, first.info.rerun_config,
                            first.info.rerun_inputs,         outcome.out_dir};
  CorpusFiles files = corpus_files(header, outcomes, std::move(entries));
  const io::RunCounts& c = files.manifest.counts;
  outcome.clips = c.clips;
  outcome.converted = c.converted;
  outcome.skipped = c.skipped;
  outcome.failed = c.failed;
  outcome.not_run = c.not_run;

  const fs::path out = outcome.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    outcome.file_errors.push_back(core::make_error(core::ErrorCode::Io, out.string(), 0, 0, "cannot create: " + ec.message()));
    return outcome;
  }
  outcome.temp_files_removed = remove_temp_files(out, {});
  const auto previous_text = io::read_file_bytes((out / "manifest.json").string());
  for (const auto& [shard, o] : clips) {
    const io::ClipEntry& e = o->entry;
    std::vector<std::pair<std::string, std::string>> listed;  // path, sha256
    for (const io::OutputFile& f : e.outputs) listed.emplace_back(f.path, f.sha256);
    if (o->status == ClipStatus::Converted || o->status == ClipStatus::Skipped) listed.emplace_back(e.id + "/clip.json", "");
    for (const auto& [path, sha] : listed) {
      switch (copy_listed(*shard, out, path, sha, e.id, outcome.file_errors)) {
        case Copied::Written: ++outcome.files_copied; break;
        case Copied::Unchanged: ++outcome.files_unchanged; break;
        case Copied::Failed: break;
      }
    }
  }
  if (!outcome.file_errors.empty()) return outcome;

  const std::string manifest_text = io::format_manifest_json(files.manifest);
  const auto before = previous_text.ok() ? listed_files(*previous_text) : std::nullopt;
  const auto now = listed_files(manifest_text);
  if (before && now) {
    const StaleRemoval removed = remove_stale_outputs(out, *before, *now);
    outcome.stale_files_removed = removed.files;
    outcome.stale_files_kept = removed.kept;
  }
  for (const auto& [name, bytes] : {std::pair<const char*, const std::string*>{"manifest.json", &manifest_text},
                                    {"summary.csv", &files.summary_csv},
                                    {"report.md", &files.report_md}}) {
    const core::Status st = io::write_file_atomic((out / name).string(), *bytes);
    if (!st.ok()) outcome.file_errors.push_back(st.error());
  }
  outcome.wall_s = seconds_since(t0);
  // run-log.json: the merge's own figures and each shard's run log.
  json log;
  log["merge"] = {{"wall_s", outcome.wall_s},
                  {"files_copied", outcome.files_copied},
                  {"files_unchanged", outcome.files_unchanged},
                  {"stale_files_removed", outcome.stale_files_removed}};
  log["shards"] = json::array();
  for (const Shard& s : shards) {
    log["shards"].push_back({{"folder", absolute_path(s.folder)},
                             {"shard", fmt::format("{}/{}", s.info.index, s.info.count)},
                             {"run_log", json::parse(s.run_log, nullptr, false, true)}});
    if (log["shards"].back()["run_log"].is_discarded()) log["shards"].back()["run_log"] = nullptr;
  }
  const core::Status st = io::write_file_atomic((out / "run-log.json").string(), log.dump(1) + "\n");
  if (!st.ok()) outcome.file_errors.push_back(st.error());
  return outcome;
}

}  // namespace

MergeOutcome run_merge(const MergeRequest& req) {
  try {
    return merge(req);
  } catch (const std::exception& e) {
    MergeOutcome outcome;
    outcome.errors.push_back(std::string("internal error: ") + e.what());
    return outcome;
  } catch (...) {
    MergeOutcome outcome;
    outcome.errors.push_back("internal error");
    return outcome;
  }
}

int merge_exit_code(const MergeOutcome& outcome) {
  if (!outcome.errors.empty()) return 2;
  if (!outcome.file_errors.empty() || outcome.failed > 0 || outcome.not_run > 0) return 1;
  return 0;
}

}  // namespace footfall::pipeline
