#include "io/report/run_diff.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace footfall::io {
namespace {

bool is_failing(const std::string& status) { return status == "failed" || status == "not run"; }

// Markdown text from data: the characters that would start markup inside a list item or
// table cell are escaped ('_' is left alone: inside a word it is not emphasis, and ids are
// words).
std::string md(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '\\' || c == '`' || c == '*' || c == '[' || c == ']' || c == '<' || c == '>' || c == '|') {
      o += '\\';
    }
    o += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return o;
}

std::string pct(double share) { return fmt::format("{:.2f} %", 100.0 * share); }
std::string points(double threshold) { return fmt::format("{:.2f} percentage points", 100.0 * threshold); }

using RowKey = std::tuple<std::string, std::string, std::string>;  // clip, target, method

std::map<RowKey, double> shares(const std::vector<core::RetargetStats>& rows) {
  std::map<RowKey, double> out;
  for (const core::RetargetStats& r : rows) {
    out[{r.subject.clip, r.subject.target_name, core::method_label(r)}] = r.retarget.distorted.share;
  }
  return out;
}

void list(std::string& o, const std::string& title, const std::vector<std::string>& items) {
  o += fmt::format("## {} ({})\n\n", title, items.size());
  for (const std::string& s : items) o += "- " + md(s) + "\n";
  o += items.empty() ? "None.\n\n" : "\n";
}

}  // namespace

RunDiff diff_runs(const RunRecords& old_run, const RunRecords& new_run, double threshold) {
  RunDiff d;
  d.threshold = threshold;
  d.old_fingerprint = old_run.manifest.config_fingerprint;
  d.new_fingerprint = new_run.manifest.config_fingerprint;

  const std::map<RowKey, double> before = shares(old_run.rows);
  for (const auto& [key, share] : shares(new_run.rows)) {
    auto it = before.find(key);
    if (it != before.end() && share - it->second > threshold) {
      d.rises.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), it->second, share});
    }
  }

  std::map<std::string, const ClipEntry*> old_clips;
  for (const ClipEntry& c : old_run.manifest.clips) old_clips[c.id] = &c;
  std::set<std::string> seen;
  std::vector<const ClipEntry*> fresh;
  for (const ClipEntry& c : new_run.manifest.clips) fresh.push_back(&c);
  std::sort(fresh.begin(), fresh.end(), [](const ClipEntry* a, const ClipEntry* b) { return a->id < b->id; });
  for (const ClipEntry* c : fresh) {
    seen.insert(c->id);
    auto it = old_clips.find(c->id);
    const ClipEntry* old = it == old_clips.end() ? nullptr : it->second;
    if (!old) d.new_clips.push_back(c->id);
    if (is_failing(c->status) && !(old && is_failing(old->status))) {
      d.new_failures.push_back({c->id, c->input, c->status, c->stage,
                                c->error ? core::format_error(*c->error) : std::string(), old != nullptr});
    }
    if (old && old->facts && c->facts && old->facts->sha256 != c->facts->sha256) {
      d.changed_inputs.push_back({c->id, c->input, old->facts->sha256, c->facts->sha256});
    }
    if (old && old->facts && !c->facts) d.unhashed_inputs.push_back(c->id);
  }
  for (const auto& [id, entry] : old_clips) {
    if (!seen.contains(id)) d.removed_clips.push_back(id);
  }

  std::map<std::string, std::string> old_targets, new_targets;
  for (const TargetRef& t : old_run.manifest.targets) old_targets[t.name] = t.spec;
  for (const TargetRef& t : new_run.manifest.targets) new_targets[t.name] = t.spec;
  for (const auto& [name, spec] : new_targets) {
    auto it = old_targets.find(name);
    if (it == old_targets.end()) {
      d.new_targets.push_back(name);
    } else if (it->second != spec) {
      d.changed_targets.push_back({name, it->second, spec});
    }
  }
  for (const auto& [name, spec] : old_targets) {
    if (!new_targets.contains(name)) d.removed_targets.push_back(name);
  }
  return d;
}

std::string format_diff_md(const RunDiff& d, const std::string& old_label, const std::string& new_label) {
  std::string o = "# Footfall run diff\n\n";
  o += fmt::format("Old run: {} (config fingerprint {}). New run: {} (config fingerprint {}){}.\n\n",
                   md(old_label), md(d.old_fingerprint), md(new_label), md(d.new_fingerprint),
                   d.old_fingerprint == d.new_fingerprint ? "" : ": the config changed");
  o += fmt::format("Verdict: **{}** ({} distorted-share rises of more than {}, {} newly failing clips).\n\n",
                   d.regressed() ? "regressions" : "no regressions", d.rises.size(), points(d.threshold),
                   d.new_failures.size());

  o += fmt::format("## Distorted share rose by more than {} ({})\n\n", points(d.threshold), d.rises.size());
  if (d.rises.empty()) {
    o += "None.\n\n";
  } else {
    o += "| clip | target | method | old | new | rise |\n|---|---|---|---:|---:|---:|\n";
    for (const ShareRise& r : d.rises) {
      o += fmt::format("| {} | {} | {} | {} | {} | +{} |\n", md(r.clip), md(r.target), md(r.method),
                       pct(r.old_share), pct(r.new_share), pct(r.new_share - r.old_share));
    }
    o += "\n";
  }

  o += fmt::format("## Newly failing clips ({})\n\n", d.new_failures.size());
  for (const NewFailure& f : d.new_failures) {
    o += fmt::format("- {} ({}{}): {}", md(f.id), md(f.input), f.existed ? "" : ", new clip", md(f.status));
    if (!f.stage.empty()) o += fmt::format(" at stage {}", md(f.stage));
    if (!f.error.empty()) o += ": " + md(f.error);
    o += "\n";
  }
  o += d.new_failures.empty() ? "None.\n\n" : "\n";

  list(o, "New clips", d.new_clips);
  list(o, "Removed clips", d.removed_clips);

  o += fmt::format("## Changed inputs ({})\n\n", d.changed_inputs.size());
  for (const InputChange& c : d.changed_inputs) {
    o += fmt::format("- {} ({}): sha256 {} -> {}\n", md(c.id), md(c.input), md(c.old_sha256), md(c.new_sha256));
  }
  o += d.changed_inputs.empty() ? "None.\n\n" : "\n";
  if (!d.unhashed_inputs.empty()) {
    o += "Not compared: the new run failed before it loaded (and hashed) the input of ";
    for (std::size_t i = 0; i < d.unhashed_inputs.size(); ++i) o += (i ? ", " : "") + md(d.unhashed_inputs[i]);
    o += ".\n\n";
  }

  o += fmt::format("## Changed targets ({})\n\n", d.changed_targets.size());
  for (const TargetChange& t : d.changed_targets) {
    o += fmt::format("- {}: {} -> {}\n", md(t.name), md(t.old_spec), md(t.new_spec));
  }
  o += d.changed_targets.empty() ? "None.\n\n" : "\n";
  list(o, "New targets", d.new_targets);
  list(o, "Removed targets", d.removed_targets);
  return o;
}

std::string format_diff_summary(const RunDiff& d) {
  return fmt::format(
      "{}: {} distorted-share rises of more than {}, {} newly failing, {} new and {} removed clips, {} changed inputs, {} "
      "changed targets{}\n",
      d.regressed() ? "regressions" : "no regressions", d.rises.size(), points(d.threshold), d.new_failures.size(),
      d.new_clips.size(), d.removed_clips.size(), d.changed_inputs.size(), d.changed_targets.size(),
      d.old_fingerprint == d.new_fingerprint ? "" : ", config changed");
}

}  // namespace footfall::io
