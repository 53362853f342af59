#include "io/report/corpus_files.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "io/report/report_json.h"
#include "io/report/stats_json.h"

namespace footfall::io {
namespace {

namespace rj = report_json;

template <class V, class S>
void visit_facts(V& v, S& f) {
  v.field("sha256", f.sha256);
  v.field("bytes", f.bytes);
  v.optional_object("skeleton", f.skeleton, [](V& w, auto& s) {
    w.field("path", s.path);
    w.field("sha256", s.sha256);
  });
  v.field("config_fingerprint", f.config_fingerprint);
  v.field("frames", f.frames);
  v.field("fps", f.fps);
  v.field("declared_frames", f.declared_frames);
  v.field("converter_frames_trimmed", f.converter_frames_trimmed);
  v.field("frame_rate_source", f.frame_rate_source);
  v.field("unit_m", f.unit_m);
  v.field("unit", f.unit);
  v.field("up_axis", f.up_axis);
  v.field("floor_height_m", f.floor_height_m);
  v.field("ground_height_m", f.ground_height_m);
}

// Everything of an entry but its rows, stage and error.
template <class V, class S>
void visit_entry(V& v, S& e) {
  v.field("id", e.id);
  v.field("input", e.input);
  v.field("root", e.root);
  v.field("status", e.status);
  v.optional_group("sha256", e.facts, [](V& w, auto& f) { visit_facts(w, f); });
  v.array("outputs", e.outputs, [](V& w, auto& o) {
    w.field("path", o.path);
    w.field("sha256", o.sha256);
    w.field("bytes", o.bytes);
  });
}

// The entry and its rows, each a stats record without its own schema_version.
template <class V, class S>
void visit_clip_json(V& v, S& e) {
  visit_entry(v, e);
  v.array("rows", e.rows, [](V& r, auto& s) { rj::visit_stats(r, s); });
}

template <class V, class S>
void visit_error(V& v, S& e) {
  v.field("code", e.code);
  v.field("file", e.file);
  v.field("line", e.line);
  v.field("column", e.column);
  v.field("message", e.message);
  v.computed("formatted", [&] { return core::format_error(e); });
}

// A manifest's clip: the entry, and for a failed clip its stage and error.
template <class V, class S>
void visit_manifest_clip(V& v, S& e) {
  visit_entry(v, e);
  v.optional_object("error", e.error, [](V& w, auto& err) { visit_error(w, err); });
  if (e.error) v.field("stage", e.stage);
}

template <class V, class S>
void visit_manifest(V& v, S& m) {
  v.field("footfall_version", m.footfall_version);
  v.field("config", m.config);
  v.field("config_fingerprint", m.config_fingerprint);
  v.array("targets", m.targets, [](V& t, auto& r) {
    t.field("name", r.name);
    t.field("spec", r.spec);
  });
  v.field("methods", m.methods);
  v.object("counts", [&](V& c) {
    c.field("clips", m.counts.clips);
    c.field("converted", m.counts.converted);
    c.field("skipped", m.counts.skipped);
    c.field("failed", m.counts.failed);
    c.field("not_run", m.counts.not_run);
    c.field("outputs", m.counts.outputs);
  });
  v.array("clips", m.clips, [](V& c, auto& e) { visit_manifest_clip(c, e); });
  v.optional_array("stale", m.stale, [](V& f, auto& x) {
    f.field("path", x.path);
    f.field("sha256", x.sha256);
    f.field("clip", x.clip);
  });
  v.optional_object("shard", m.shard, [](V& w, auto& x) {
    w.field("index", x.index);
    w.field("count", x.count);
    w.field("balance", x.balance);
    w.field("corpus_clips", x.corpus_clips);
    w.field("corpus_sha256", x.corpus_sha256);
    w.field("rerun_config", x.rerun_config);
    w.field("rerun_inputs", x.rerun_inputs);
  });
  v.field("timings", m.timings);
}

constexpr std::string_view kSummaryCsvHeader =
    "clip,target,method,frames,scale,ground_delta_m,unreachable_frames,penetration_frames,penetration_share,"
    "floating_frames,floating_share,sliding_frames,sliding_share,drift_frames,drift_share,distorted_frames,"
    "distorted_share,penetration_max_m,floating_max_m,sliding_max_m_s,drift_max_m,foot_skating_ratio,phys_err_mm\n";

// The method and ground match whose core::method_label is label.
bool parse_method_label(const std::string& label, core::RetargetStats* r) {
  for (const auto& m : core::kRetargetMethodNames) {
    r->method = m.value;
    r->ground_match.reset();
    if (core::method_label(*r) == label) return true;
    if (!core::solves_legs(m.value)) continue;  // only the methods that solve the legs have step f
    for (const auto& gm : core::kGroundMatchNames) {
      r->ground_match = gm.value;
      if (core::method_label(*r) == label) return true;
    }
  }
  return false;
}

std::string g(double v) { return fmt::format("{:.6g}", v); }

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=+:,") ==
                        std::string::npos) {
    return s;
  }
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// The records in output order: clip, target name, method label.
std::vector<const core::RetargetStats*> sorted(const std::vector<core::RetargetStats>& rows) {
  std::vector<const core::RetargetStats*> out;
  out.reserve(rows.size());
  for (const core::RetargetStats& r : rows) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(), [](const core::RetargetStats* a, const core::RetargetStats* b) {
    return std::forward_as_tuple(a->subject.clip, a->subject.target_name, core::method_label(*a)) <
           std::forward_as_tuple(b->subject.clip, b->subject.target_name, core::method_label(*b));
  });
  return out;
}

}  // namespace

std::string format_clip_entry_json(const ClipEntry& entry) {
  return rj::format_document([&](rj::Writer& w) { visit_clip_json(w, entry); });
}

core::Result<ClipEntry> parse_clip_entry_json(std::string_view text, const std::string& path) {
  return rj::parse_document<ClipEntry>(text, path, "clip entry",
                                       [](rj::Reader& r, ClipEntry& e) { visit_clip_json(r, e); });
}

std::string format_manifest_json(const CorpusManifest& m) {
  return rj::format_document([&](rj::Writer& w) { visit_manifest(w, m); });
}

core::Result<CorpusManifest> parse_manifest_json(std::string_view text, const std::string& path) {
  return rj::parse_document<CorpusManifest>(text, path, "manifest",
                                            [](rj::Reader& r, CorpusManifest& m) { visit_manifest(r, m); });
}

std::string format_summary_csv(const std::vector<core::RetargetStats>& rows) {
  std::string o(kSummaryCsvHeader);
  for (const core::RetargetStats* s : sorted(rows)) {
    const core::MetricsSummary& m = s->retarget;
    o += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                     csv_field(s->subject.clip), csv_field(s->subject.target_name),
                     csv_field(core::method_label(*s)), m.num_frames, g(s->scale), g(s->ground_delta_m),
                     s->unreachable_frames, m.penetration.frames, g(m.penetration.share), m.floating.frames,
                     g(m.floating.share), m.sliding.frames, g(m.sliding.share), m.drift.frames, g(m.drift.share),
                     m.distorted.frames, g(m.distorted.share), g(m.penetration_m.max), g(m.floating_m.max),
                     g(m.sliding_m_s.max), g(m.drift_m.max), g(m.published.foot_skating_ratio),
                     g(m.published.phys_err_mm));
  }
  return o;
}

std::string format_report_md(const CorpusReport& r) {
  std::string o = "# Footfall run report\n\n";
  o += fmt::format("Config: `{}` (fingerprint {}). Targets: {}. Methods: {}.\n\n", r.config_path,
                   r.config_fingerprint, r.targets, r.methods);
  o += fmt::format("Clips: {} scanned, {} converted, {} up to date, {} failed, {} not run.\n\n", r.counts.clips,
                   r.counts.converted, r.counts.skipped, r.counts.failed, r.counts.not_run);
  o += "## Distortion per clip and method (Table 2 style)\n\n";
  o += "Frames flagged over all targets of the clip (frames x targets), and their share.\n\n";
  o += "| clip | method | frames x targets | penetration | floating | sliding | drift | distorted |\n";
  o += "|---|---|---:|---:|---:|---:|---:|---:|\n";
  const std::vector<const core::RetargetStats*> rows = sorted(r.rows);
  for (std::size_t begin = 0; begin < rows.size();) {
    const std::string& clip = rows[begin]->subject.clip;
    std::map<std::string, std::array<long, 6>> agg;  // method -> frames, pen, flo, sli, dri, dis
    std::size_t end = begin;
    for (; end < rows.size() && rows[end]->subject.clip == clip; ++end) {
      const core::MetricsSummary& m = rows[end]->retarget;
      auto& a = agg[core::method_label(*rows[end])];
      a[0] += m.num_frames;
      a[1] += m.penetration.frames;
      a[2] += m.floating.frames;
      a[3] += m.sliding.frames;
      a[4] += m.drift.frames;
      a[5] += m.distorted.frames;
    }
    for (const auto& [method, counts] : agg) {
      const auto& a = counts;  // clang 14 cannot capture a structured binding in a lambda
      auto cell = [&](long n) {
        return fmt::format("{} ({:.1f} %)", n,
                           a[0] > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(a[0]) : 0.0);
      };
      o += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", clip, method, a[0], cell(a[1]), cell(a[2]),
                       cell(a[3]), cell(a[4]), cell(a[5]));
    }
    begin = end;
  }
  o += "\n## Failures\n\n";
  for (const ReportFailure& f : r.failures) {
    o += fmt::format("- **{}** ({}), stage `{}`: ", f.id, f.input, f.stage);
    o += f.error ? "`" + core::format_error(*f.error) + "`\n" : std::string("not run (fail-fast)\n");
    std::string cmd = "footfall run " + shell_quote(r.rerun_config);
    for (const std::string& in : r.rerun_inputs) cmd += " --input " + shell_quote(in);
    cmd += " --only " + shell_quote(f.path) + " --out " + shell_quote(r.rerun_out);
    o += "  re-run: `" + cmd + "`\n";
  }
  if (r.failures.empty()) o += "None.\n";
  return o;
}

std::optional<std::vector<core::RetargetStats>> parse_summary_csv(std::string_view text) {
  if (!text.starts_with(kSummaryCsvHeader)) return std::nullopt;
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = kSummaryCsvHeader.size(); i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      records.push_back(std::move(fields));
      fields.assign(1, "");
    } else {
      fields.back() += c;
    }
  }
  if (quoted || fields.size() != 1 || !fields[0].empty()) return std::nullopt;  // no final newline
  std::vector<core::RetargetStats> out;
  for (const std::vector<std::string>& f : records) {
    if (f.size() != 23) return std::nullopt;
    bool ok = true;
    const auto num = [&](std::size_t k) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
      ok &= ec == std::errc() && end == f[k].data() + f[k].size();
      return v;
    };
    const auto count = [&](std::size_t k) {
      int v = 0;
      const auto [end, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
      ok &= ec == std::errc() && end == f[k].data() + f[k].size();
      return v;
    };
    core::RetargetStats r;
    r.subject.clip = f[0];
    r.subject.target_name = f[1];
    if (!parse_method_label(f[2], &r)) return std::nullopt;
    core::MetricsSummary& m = r.retarget;
    m.num_frames = count(3);
    r.scale = num(4);
    r.ground_delta_m = num(5);
    r.unreachable_frames = count(6);
    core::FlagStats* flags[] = {&m.penetration, &m.floating, &m.sliding, &m.drift, &m.distorted};
    for (std::size_t k = 0; k < 5; ++k) *flags[k] = {count(7 + 2 * k), num(8 + 2 * k)};
    m.penetration_m.max = num(17);
    m.floating_m.max = num(18);
    m.sliding_m_s.max = num(19);
    m.drift_m.max = num(20);
    m.published.foot_skating_ratio = num(21);
    m.published.phys_err_mm = num(22);
    if (!ok) return std::nullopt;
    out.push_back(std::move(r));
  }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace footfall::io
