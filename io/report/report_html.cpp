#include "io/report/report_html.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace footfall::io {
namespace {

using H = std::string;

// Percent-encodes a relative path for href (everything but unreserved characters and '/').
std::string href(std::string_view path) {
  std::string o;
  for (unsigned char c : path) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                       c == '_' || c == '.' || c == '~' || c == '/';
    o += plain ? std::string(1, static_cast<char>(c)) : fmt::format("%{:02X}", c);
  }
  return html_escape(o);
}

std::string pct(double share) { return fmt::format("{:.2f} %", 100.0 * share); }

constexpr std::array<const char*, 8> kPalette = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                                 "#8c564b", "#e377c2", "#7f7f7f", "#17becf"};

// Distorted frames over all targets, per clip and method label (as report.md counts them).
struct Agg {
  long frames = 0, distorted = 0;
  double share() const { return frames > 0 ? static_cast<double>(distorted) / static_cast<double>(frames) : 0.0; }
};

H bar_chart(const std::vector<core::RetargetStats>& rows, const std::vector<std::string>& method_order) {
  std::map<std::string, std::map<std::string, Agg>> per_clip;
  std::set<std::string> method_set;
  for (const core::RetargetStats& r : rows) {
    const std::string m = core::method_label(r);
    Agg& a = per_clip[r.subject.clip][m];
    a.frames += r.retarget.num_frames;
    a.distorted += r.retarget.distorted.frames;
    method_set.insert(m);
  }
  // The manifest's method order (copy, root-scale, limb-vector...), then any other label.
  std::vector<std::string> methods;
  for (const std::string& m : method_order) {
    if (method_set.erase(m)) methods.push_back(m);
  }
  methods.insert(methods.end(), method_set.begin(), method_set.end());
  // The clips to show: the largest shares, then in clip order.
  std::vector<std::pair<double, std::string>> by_share;
  for (const auto& [clip, ms] : per_clip) {
    double worst = 0.0;
    for (const auto& [m, a] : ms) worst = std::max(worst, a.share());
    by_share.emplace_back(-worst, clip);
  }
  std::sort(by_share.begin(), by_share.end());
  if (by_share.size() > kReportChartMaxClips) by_share.resize(kReportChartMaxClips);
  std::vector<std::string> clips;
  double top = 0.0;
  for (const auto& [neg, clip] : by_share) {
    clips.push_back(clip);
    top = std::max(top, -neg);
  }
  std::sort(clips.begin(), clips.end());
  const double axis_max = std::max(0.1, std::ceil(top * 10.0 - 1e-9) / 10.0);  // whole 10 % steps

  const int label_w = 260, plot_w = 640, bar_h = 12, bar_gap = 2, group_gap = 10, top_pad = 30;
  const int group_h = static_cast<int>(methods.size()) * (bar_h + bar_gap) + group_gap;
  const int height = top_pad + static_cast<int>(clips.size()) * group_h + 20;
  const int width = label_w + plot_w + 80;
  H o = fmt::format("<svg class=\"chart\" role=\"img\" aria-label=\"distorted share per clip and method\" "
                    "viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\">\n",
                    width, height, width, height);
  o += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", width, height);
  for (int t = 0; t <= 10; ++t) {
    const double x = label_w + plot_w * t / 10.0;
    o += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"#dddddd\"/>\n", x, top_pad - 6, x,
                     height - 20);
    if (t % 2 == 0) {
      o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" class=\"tick\">{:.0f} %</text>\n", x,
                       top_pad - 10, 100.0 * axis_max * t / 10.0);
    }
  }
  int y = top_pad;
  for (const std::string& clip : clips) {
    o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" class=\"label\">{}</text>\n", label_w - 8,
                     y + (group_h - group_gap) / 2 + 4, html_escape(clip));
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const auto it = per_clip[clip].find(methods[k]);
      if (it != per_clip[clip].end()) {
        const double share = it->second.share();
        const double w = plot_w * std::min(1.0, share / axis_max);
        o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{}\" fill=\"{}\"><title>{} {}: {}</title>"
                         "</rect>\n",
                         label_w, y, w, bar_h, kPalette[k % kPalette.size()], html_escape(clip),
                         html_escape(methods[k]), pct(share));
        o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" class=\"value\">{}</text>\n", label_w + w + 4, y + bar_h - 2,
                         pct(share));
      }
      y += bar_h + bar_gap;
    }
    y += group_gap;
  }
  o += "</svg>\n<p class=\"legend\">";
  for (std::size_t k = 0; k < methods.size(); ++k) {
    o += fmt::format("<span class=\"swatch\" style=\"background:{}\"></span>{} ", kPalette[k % kPalette.size()],
                     html_escape(methods[k]));
  }
  o += "</p>\n";
  if (per_clip.size() > clips.size()) {
    o += fmt::format("<p>The {} clips with the largest shares of {}; summary.csv has them all.</p>\n", clips.size(),
                     per_clip.size());
  }
  return o;
}

H foot_plot(const FootPlot& p) {
  H o = fmt::format("<h3>{} &mdash; {} / {}: {} distorted</h3>\n", html_escape(p.clip), html_escape(p.target),
                    html_escape(p.method), pct(p.share));
  if (p.tracks.empty() || p.tracks.front().height_m.empty()) {
    o += "<p>No foot heights: " + html_escape(p.note) + "</p>\n";
    return o;
  }
  const std::size_t frames = p.tracks.front().height_m.size();
  double lo = p.ground_m, hi = p.ground_m;
  for (const HeightTrack& t : p.tracks) {
    for (float v : t.height_m) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, static_cast<double>(v));
      hi = std::max(hi, static_cast<double>(v));
    }
  }
  const double pad = std::max(0.01, 0.05 * (hi - lo));
  lo -= pad;
  hi += pad;
  const int left = 60, plot_w = 880, top = 10, plot_h = 240, width = left + plot_w + 20, height = top + plot_h + 40;
  const double duration = p.fps > 0 ? static_cast<double>(frames) / p.fps : static_cast<double>(frames);
  auto px = [&](double f) { return left + plot_w * (frames > 1 ? f / static_cast<double>(frames - 1) : 0.0); };
  auto py = [&](double v) { return top + plot_h * (hi - v) / (hi - lo); };
  o += fmt::format("<svg class=\"feet\" role=\"img\" aria-label=\"heel and toe height of {}\" viewBox=\"0 0 {} {}\" "
                   "width=\"{}\" height=\"{}\">\n",
                   html_escape(p.clip), width, height, width, height);
  o += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", width, height);
  // Distorted frames: one shaded band per run of frames.
  const double step = frames > 1 ? plot_w / static_cast<double>(frames - 1) : plot_w;
  for (std::size_t f = 0; f < p.distorted.size() && f < frames;) {
    if (!p.distorted[f]) {
      ++f;
      continue;
    }
    std::size_t end = f;
    while (end < p.distorted.size() && end < frames && p.distorted[end]) ++end;
    const double x0 = std::max<double>(left, px(static_cast<double>(f)) - step / 2);
    const double x1 = std::min<double>(left + plot_w, px(static_cast<double>(end - 1)) + step / 2);
    o += fmt::format("<rect x=\"{:.1f}\" y=\"{}\" width=\"{:.1f}\" height=\"{}\" fill=\"#fde0dd\"/>\n", x0, top,
                     x1 - x0, plot_h);
    f = end;
  }
  for (int t = 0; t <= 4; ++t) {
    const double v = lo + (hi - lo) * t / 4.0;
    o += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#dddddd\"/>\n", left, py(v),
                     left + plot_w, py(v));
    o += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\" class=\"tick\">{:.2f} m</text>\n", left - 4,
                     py(v) + 4, v);
  }
  for (int t = 0; t <= 5; ++t) {
    const double x = left + plot_w * t / 5.0;
    o += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" class=\"tick\">{:.2f} s</text>\n", x,
                     top + plot_h + 16, duration * t / 5.0);
  }
  o += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#333333\" "
                   "stroke-dasharray=\"2 3\"><title>ground {:.3f} m</title></line>\n",
                   left, py(p.ground_m), left + plot_w, py(p.ground_m), p.ground_m);
  for (const HeightTrack& t : p.tracks) {
    o += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"{} points=\"",
                     t.left ? (t.toe ? "#6baed6" : "#08519c") : (t.toe ? "#fb6a4a" : "#a50f15"),
                     t.toe ? " stroke-dasharray=\"5 3\"" : "");
    for (std::size_t f = 0; f < t.height_m.size() && f < frames; ++f) {
      const double v = std::isfinite(t.height_m[f]) ? t.height_m[f] : p.ground_m;
      o += fmt::format("{}{:.1f},{:.1f}", f ? " " : "", px(static_cast<double>(f)), py(v));
    }
    o += fmt::format("\"><title>{}</title></polyline>\n", html_escape(t.label));
  }
  o += "</svg>\n<p class=\"legend\">";
  for (const HeightTrack& t : p.tracks) {
    o += fmt::format("<span class=\"swatch{}\" style=\"background:{}\"></span>{} ", t.toe ? " dashed" : "",
                     t.left ? (t.toe ? "#6baed6" : "#08519c") : (t.toe ? "#fb6a4a" : "#a50f15"),
                     html_escape(t.label));
  }
  o += "<span class=\"swatch\" style=\"background:#fde0dd\"></span>distorted frames; dotted: the ground. From <a "
       "href=\"" + href(p.motion_file) + "\">" + html_escape(p.motion_file) + "</a>" +
       (p.note.empty() ? "" : ", " + html_escape(p.note)) + ".</p>\n";
  return o;
}

H list_items(const std::vector<std::string>& items) {
  H o;
  for (const std::string& s : items) o += "<li>" + html_escape(s) + "</li>";
  return o;
}

H diff_section(const RunDiff& d, const std::string& old_label, const std::string& new_label) {
  H o = "<section class=\"diff\">\n<h2>Changes since the previous run</h2>\n";
  o += fmt::format("<p>Old run {} (config fingerprint {}), this run {} (config fingerprint {}). <strong>{}</strong>.</p>\n",
                   html_escape(old_label), html_escape(d.old_fingerprint), html_escape(new_label),
                   html_escape(d.new_fingerprint), d.regressed() ? "Regressions" : "No regressions");
  std::vector<std::string> empty;  // listed in one line at the end
  auto block = [&](const std::string& title, std::size_t n, const H& items) {
    if (n == 0) {
      empty.push_back(title);
      return;
    }
    o += fmt::format("<h3>{} ({})</h3>\n<ul>{}</ul>\n", html_escape(title), n, items);
  };
  H rises;
  for (const ShareRise& r : d.rises) {
    rises += fmt::format("<li>{} &mdash; {} / {}: {} &rarr; {}</li>", html_escape(r.clip), html_escape(r.target),
                         html_escape(r.method), pct(r.old_share), pct(r.new_share));
  }
  block(fmt::format("Distorted share rose by more than {:.2f} percentage points", 100.0 * d.threshold), d.rises.size(),
        rises);
  H fails;
  for (const NewFailure& f : d.new_failures) {
    fails += "<li>" + html_escape(f.id) + " (" + html_escape(f.input) + "): " + html_escape(f.status) +
             (f.stage.empty() ? "" : " at stage " + html_escape(f.stage)) +
             (f.error.empty() ? "" : ": <code>" + html_escape(f.error) + "</code>") + "</li>";
  }
  block("Newly failing clips", d.new_failures.size(), fails);
  block("New clips", d.new_clips.size(), list_items(d.new_clips));
  block("Removed clips", d.removed_clips.size(), list_items(d.removed_clips));
  H inputs;
  for (const InputChange& c : d.changed_inputs) {
    inputs += "<li>" + html_escape(c.id) + " (" + html_escape(c.input) + ")</li>";
  }
  block("Changed inputs", d.changed_inputs.size(), inputs);
  if (!d.unhashed_inputs.empty()) {
    o += "<p>Inputs not compared (the new run failed before it loaded and hashed them): ";
    for (std::size_t k = 0; k < d.unhashed_inputs.size(); ++k) o += (k ? ", " : "") + html_escape(d.unhashed_inputs[k]);
    o += ".</p>\n";
  }
  H targets;
  for (const TargetChange& t : d.changed_targets) {
    targets += "<li>" + html_escape(t.name) + ": <code>" + html_escape(t.old_spec) + "</code> &rarr; <code>" +
               html_escape(t.new_spec) + "</code></li>";
  }
  block("Changed targets", d.changed_targets.size(), targets);
  block("New targets", d.new_targets.size(), list_items(d.new_targets));
  block("Removed targets", d.removed_targets.size(), list_items(d.removed_targets));
  if (!empty.empty()) {
    o += "<p>None of these: ";
    for (std::size_t k = 0; k < empty.size(); ++k) o += (k ? "; " : "") + html_escape(empty[k]);
    o += ".</p>\n";
  }
  return o + "</section>\n";
}

H clip_table(const CorpusManifest& m) {
  H o = "<table>\n<tr><th>clip</th><th>status</th><th>input</th><th>files</th></tr>\n";
  for (const ClipEntry& c : m.clips) {
    o += "<tr><td>" + html_escape(c.id) + "</td><td>" + html_escape(c.status) + "</td><td>" + html_escape(c.input) +
         "</td><td>";
    const std::string prefix = c.id + "/";
    for (std::size_t k = 0; k < c.outputs.size(); ++k) {
      const std::string& path = c.outputs[k].path;
      const std::string text = path.starts_with(prefix) ? path.substr(prefix.size()) : path;
      o += (k ? " " : "") + std::string("<a href=\"") + href(path) + "\">" + html_escape(text) + "</a>";
    }
    if (c.error) o += "<code>" + html_escape(c.stage + ": " + core::format_error(*c.error)) + "</code>";
    o += "</td></tr>\n";
  }
  return o + "</table>\n";
}

constexpr const char* kStyle =
    "body{font-family:system-ui,-apple-system,\"Segoe UI\",Roboto,\"Noto Sans\",\"DejaVu Sans\",sans-serif;"
    "margin:1.5em;color:#222;background:#fff;max-width:1000px}"
    "h1{font-size:1.6em}h2{font-size:1.3em;margin-top:1.5em}h3{font-size:1.05em}"
    "svg{display:block;max-width:100%;height:auto}"
    "svg text{font-family:inherit}.tick{font-size:11px;fill:#555}.label{font-size:12px;fill:#222}"
    ".value{font-size:10px;fill:#333}"
    ".legend{font-size:0.9em}.swatch{display:inline-block;width:14px;height:10px;margin:0 4px 0 10px}"
    ".swatch.dashed{height:4px;vertical-align:middle}"
    "table{border-collapse:collapse;font-size:0.85em}td,th{border:1px solid #ccc;padding:3px 6px;"
    "vertical-align:top;text-align:left}td a{margin-right:0.5em;white-space:nowrap}"
    ".diff{border:2px solid #c33;padding:0 1em 1em;margin-bottom:1em}code{font-size:0.9em}";

}  // namespace

std::string html_escape(std::string_view text) {
  std::string o;
  o.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::vector<const core::RetargetStats*> worst_rows(const std::vector<core::RetargetStats>& rows, std::size_t count) {
  std::map<std::string, const core::RetargetStats*> per_clip;
  auto key = [](const core::RetargetStats* r) {
    return std::make_tuple(r->subject.clip, r->subject.target_name, core::method_label(*r));
  };
  for (const core::RetargetStats& r : rows) {
    const core::RetargetStats*& best = per_clip[r.subject.clip];
    if (!best || r.retarget.distorted.share > best->retarget.distorted.share ||
        (r.retarget.distorted.share == best->retarget.distorted.share && key(&r) < key(best))) {
      best = &r;
    }
  }
  std::vector<const core::RetargetStats*> out;
  for (const auto& [clip, r] : per_clip) out.push_back(r);
  std::stable_sort(out.begin(), out.end(), [](const core::RetargetStats* a, const core::RetargetStats* b) {
    return a->retarget.distorted.share > b->retarget.distorted.share;
  });
  if (out.size() > count) out.resize(count);
  return out;
}

std::string format_report_html(const ReportPage& page) {
  const CorpusManifest& m = *page.manifest;
  H o = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<title>Footfall run report</title>\n<style>";
  o += kStyle;
  o += "</style>\n</head>\n<body>\n<h1>Footfall run report</h1>\n";
  if (page.diff) o += diff_section(*page.diff, page.diff_old_label, page.diff_new_label);
  o += fmt::format("<p>Config {} (fingerprint {}), Footfall {}. Clips: {} scanned, {} converted, {} up to date, {} "
                   "failed, {} not run; {} results (clip &times; target &times; method). Targets: ",
                   html_escape(m.config), html_escape(m.config_fingerprint), html_escape(m.footfall_version),
                   m.counts.clips, m.counts.converted, m.counts.skipped, m.counts.failed, m.counts.not_run,
                   m.counts.outputs);
  for (std::size_t k = 0; k < m.targets.size(); ++k) {
    o += (k ? ", " : "") + html_escape(m.targets[k].name);
  }
  o += ". Files: <a href=\"manifest.json\">manifest.json</a>, <a href=\"summary.csv\">summary.csv</a>, "
       "<a href=\"report.md\">report.md</a>.</p>\n";
  o += "<h2>Distorted share per clip and method</h2>\n<p>Distorted frames over all targets of the clip "
       "(frames &times; targets), as report.md counts them.</p>\n";
  o += bar_chart(*page.rows, m.methods);
  o += fmt::format("<h2>Heel and toe height of the worst clips</h2>\n<p>The {} clips with the largest distorted "
                   "share, each at its worst target and method: the ankle (heel) and toe-tip height per frame.</p>\n",
                   page.worst.size());
  for (const FootPlot& p : page.worst) o += foot_plot(p);
  o += "<h2>Clips</h2>\n";
  o += clip_table(m);
  o += "</body>\n</html>\n";
  return o;
}

}  // namespace footfall::io
