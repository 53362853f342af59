// footfall results --data DIR -o docs/results.md: the paper's experiment on real CMU clips
// (Table 2: distorted frames per method), written as markdown.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/clip_stats.h"
#include "core/rotation.h"
#include "io/file_bytes.h"
#include "pipeline/retarget_clip.h"
#include "tools/footfall/command.h"

namespace footfall::cli {
namespace {

struct ResultsArgs {
  std::string data;
  std::string output;
  // The paper's four motions first; then clips whose source has a glitch (05_20: one toe dip
  // of 10 cm) or that the metrics prototype found hard (16_36, 07_12).
  std::vector<std::string> clips{"12_01", "16_05", "75_16", "87_04", "16_36", "07_12", "05_20"};
};

bool is_paper_clip(const std::string& id) {
  return id == "12_01" || id == "16_05" || id == "75_16" || id == "87_04";
}

struct Variant {
  std::string target;
  core::RetargetMethod method;
  core::GroundMatch ground;
  bool ground_matters;  // only the methods that solve the legs have step f
};

// The variants per target, in this order (ClipRun::runs holds them target by target).
enum VariantIndex { kCopy = 0, kRootScale, kLimbPaper, kLimbRobust, kLock, kPerTarget };
constexpr const char* kTargets[] = {"paper-table1", "uniform-60"};

std::string variant_name(const Variant& v) {
  std::string s(core::method_name(v.method));
  if (v.ground_matters) s += fmt::format(" ({})", core::ground_match_name(v.ground));
  return s;
}

std::string share(const core::FlagStats& f) { return fmt::format("{} ({:.2f} %)", f.frames, 100.0 * f.share); }

std::string flags_row(const core::MetricsSummary& m) {
  return fmt::format("{} | {} | {} | {} | **{}**", m.penetration.frames, m.floating.frames, m.sliding.frames,
                     m.drift.frames, share(m.distorted));
}

std::string published_row(const core::MetricsSummary& m) {
  return fmt::format("{:.3f} | {:.1f} | {:.1f} | {:.2f} | {:.3f} | {:.2f}", m.published.foot_skating_ratio,
                     m.published.penetrate_mm, m.published.float_mm, m.published.skate_mm,
                     m.published.foot_skating_ratio_leg_scaled, m.published.skate_leg_scaled_mm);
}

// Contact-lock's result against limb-vector's (robust ground match, same target), frame by
// frame, measured on both poses here rather than taken from the lock's own bookkeeping.
struct LockComparison {
  double max_penetration_gain_m = 0.0;  // max over frames of the penetration quantity's increase
  // Angle between the two results' leg vectors (hip -> ankle), max over leg-frames where the
  // lock's weight is 0 (and no lock was released), in a blend (0 < weight < 1) and held (1).
  double max_turn_unlocked_deg = 0.0, max_turn_blend_deg = 0.0, max_turn_held_deg = 0.0;
  int unlocked_leg_frames = 0, blend_leg_frames = 0, held_leg_frames = 0;
};

LockComparison compare_lock(const pipeline::RetargetRun& limb, const pipeline::RetargetRun& lock,
                            const core::LegChains& legs) {
  LockComparison c;
  const int n = limb.poses.num_frames;
  for (int f = 0; f < n; ++f) {
    const size_t fu = static_cast<size_t>(f);
    c.max_penetration_gain_m = std::max(
        c.max_penetration_gain_m, lock.metrics.quantities[fu].penetration_m - limb.metrics.quantities[fu].penetration_m);
    for (size_t side = 0; side < 2; ++side) {
      const core::LegChain& leg = legs.legs[side];
      const Eigen::Vector3d a = limb.poses.position(f, leg.ankle) - limb.poses.position(f, leg.hip);
      const Eigen::Vector3d b = lock.poses.position(f, leg.ankle) - lock.poses.position(f, leg.hip);
      const double turn = core::rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b)));
      const core::LegFrameState& st = lock.result.legs[fu][side];
      if (st.lock_weight == 1.0) {
        c.max_turn_held_deg = std::max(c.max_turn_held_deg, turn);
        ++c.held_leg_frames;
      } else if (st.lock_weight > 0.0) {
        c.max_turn_blend_deg = std::max(c.max_turn_blend_deg, turn);
        ++c.blend_leg_frames;
      } else if (!st.lock_released) {
        c.max_turn_unlocked_deg = std::max(c.max_turn_unlocked_deg, turn);
        ++c.unlocked_leg_frames;
      }
    }
  }
  return c;
}

struct ClipRun {
  std::string id;
  pipeline::LoadedClip source;
  core::MetricsSummary source_metrics;
  std::vector<std::pair<Variant, core::RetargetStats>> runs;  // the statistics record of each variant
  std::array<LockComparison, std::size(kTargets)> lock;       // per target
};

// The 5th percentile of the source's per-frame lowest toe-tip height (what the robust rule matches).
double source_toe_p5(const ClipRun& c) {
  std::vector<double> d = core::lowest_toe_heights_m(c.source.clip.skeleton, c.source.clip.motion, c.source.legs, 0.0);
  return core::percentile_in_place(&d, 5.0);
}

std::string percent_of(double value, double reference) {
  return reference > 0.0 ? fmt::format("{:.0f} %", 100.0 * value / reference) : std::string("-");
}

// Contact-lock beside limb-vector on target paper-table1: absolute skating, then the lock's cost.
std::string lock_section(const std::vector<ClipRun>& clips) {
  std::string md;
  md += "## Contact-lock against limb-vector (target `paper-table1`, robust ground match)\n\n";
  md += "Contact-lock (docs/method.md) is limb-vector with each foot held still while the source has it planted. "
        "Absolute skating is measured on each result on its own, with the thresholds scaled to the body's leg "
        "length, so the scaled source's figures are the source's (Skate times `scale`). The sliding flag above "
        "judges a result against the scaled source's foot velocities and so counts a lock that stops a sliding "
        "source foot as distortion: it does not favour the method.\n\n";
  md += "| clip | skating ratio: scaled source | limb-vector | contact-lock | of scaled source | Skate mm: scaled "
        "source | limb-vector | contact-lock | of scaled source | planted Skate mm: scaled source | limb-vector | "
        "contact-lock |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int ratio_met = 0, skate_met = 0, distorted_met = 0, penetration_met = 0, knee_met = 0, unlocked_met = 0;
  for (const ClipRun& c : clips) {
    const core::RetargetStats& limb = c.runs[kLimbRobust].second;
    const core::RetargetStats& lock = c.runs[kLock].second;
    const double src_ratio = c.source_metrics.published.foot_skating_ratio_leg_scaled;
    const double src_skate = lock.scale * c.source_metrics.published.skate_leg_scaled_mm;
    const core::PublishedMeasures& l = limb.retarget.published;
    const core::PublishedMeasures& k = lock.retarget.published;
    md += fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {} | {:.2f} | {:.2f} | {:.2f} | {} | {:.2f} | {:.2f} | {:.2f} |\n",
                      c.id, src_ratio, l.foot_skating_ratio_leg_scaled, k.foot_skating_ratio_leg_scaled,
                      percent_of(k.foot_skating_ratio_leg_scaled, src_ratio), src_skate, l.skate_leg_scaled_mm,
                      k.skate_leg_scaled_mm, percent_of(k.skate_leg_scaled_mm, src_skate),
                      lock.scale * c.source_metrics.published.skate_planted_leg_scaled_mm, l.skate_planted_leg_scaled_mm,
                      k.skate_planted_leg_scaled_mm);
    ratio_met += k.foot_skating_ratio_leg_scaled <= 0.5 * src_ratio ? 1 : 0;
    skate_met += k.skate_leg_scaled_mm <= 0.5 * src_skate ? 1 : 0;
  }
  md += "\nThe lock's cost. Turn: the angle between contact-lock's and limb-vector's leg vectors (hip to ankle), "
        "measured on both results' poses, maximum over the leg-frames where the lock is held (weight 1), blending "
        "(between 0 and 1) and off (0, no lock released); p99 over the leg-frames with a lock, from the result's "
        "record. Knee: peak angular acceleration of the knee (its rotation relative to the thigh, second "
        "difference over frames), deg/s^2. Penetration gain: the largest increase of a frame's penetration "
        "(docs/metrics.md) over limb-vector's.\n\n";
  md += "| clip | distorted | sliding | penetration gain cm | knee peak: source | limb-vector | contact-lock | of "
        "source | turn held max deg | blend max | off max | lock p99 | released frames |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ClipRun& c : clips) {
    const core::RetargetStats& limb = c.runs[kLimbRobust].second;
    const core::RetargetStats& lock = c.runs[kLock].second;
    const LockComparison& cmp = c.lock[0];
    const double src_knee = lock.invariants.source_knee_peak_acceleration_deg_s2;
    const double knee = lock.invariants.target_knee_peak_acceleration_deg_s2;
    const core::LockSummary summary = lock.lock.value_or(core::LockSummary{});
    md += fmt::format("| {} | {} | {} | {:.2f} | {:.0f} | {:.0f} | {:.0f} | {:.2f}x | {:.2f} | {:.2f} | {:.2e} | {:.2f} | "
                      "{} |\n",
                      c.id, share(lock.retarget.distorted), lock.retarget.sliding.frames,
                      100.0 * cmp.max_penetration_gain_m, src_knee, limb.invariants.target_knee_peak_acceleration_deg_s2,
                      knee, src_knee > 0.0 ? knee / src_knee : 0.0, cmp.max_turn_held_deg, cmp.max_turn_blend_deg,
                      cmp.max_turn_unlocked_deg, summary.p99_turn_deg, summary.released_frames);
    distorted_met += lock.retarget.distorted.share <= 0.01 ? 1 : 0;
    penetration_met += cmp.max_penetration_gain_m <= 0.01 ? 1 : 0;
    knee_met += knee <= 1.5 * src_knee ? 1 : 0;
    unlocked_met += cmp.max_turn_unlocked_deg <= 0.1 ? 1 : 0;
  }
  const size_t n = clips.size();
  md += fmt::format(
      "\nGoals, on {} clips: skating ratio at most 50 % of the scaled source's: met on {}; Skate at most 50 %: met "
      "on {}; distorted share at most 1 %: {}; no frame's penetration deeper by more than 1 cm: {}; peak knee "
      "angular acceleration within 1.5x the source's: {}; outside the locks, leg vectors within 0.1 deg of "
      "limb-vector's: {}.\n\n",
      n, ratio_met, skate_met, distorted_met, penetration_met, knee_met, unlocked_met);
  md += "The left heel of 12_01 under both methods, in the manner of the paper's Fig. 7 (drawn by "
        "`PYTHONPATH=build/release/python /usr/bin/python3 tools/contact_lock_figure.py --data ../shared/data -o "
        "docs/contact-lock-12_01.png`; the shaded frames are those the lock touches): heights are limb-vector's; "
        "while the source's heel is planted the lock holds it still where limb-vector lets it slide at up to "
        "0.1 m/s, and after heel-off the heel turns about the held toe.\n\n"
        "![12_01, left heel: height and horizontal speed, limb-vector and contact-lock](contact-lock-12_01.png)\n\n";
  return md;
}

int run_results(const ResultsArgs& a) {
  std::vector<Variant> variants;
  for (const char* target : kTargets) {
    variants.push_back({target, core::RetargetMethod::Copy, core::GroundMatch::Robust, false});
    variants.push_back({target, core::RetargetMethod::RootScale, core::GroundMatch::Robust, false});
    variants.push_back({target, core::RetargetMethod::LimbVector, core::GroundMatch::Paper, true});
    variants.push_back({target, core::RetargetMethod::LimbVector, core::GroundMatch::Robust, true});
    variants.push_back({target, core::RetargetMethod::ContactLock, core::GroundMatch::Robust, true});
  }
  std::vector<ClipRun> clips;
  for (const std::string& id : a.clips) {
    const std::string path = (std::filesystem::path(a.data) / "cmu-bvh" / (id + ".bvh")).string();
    auto loaded = pipeline::load_clip(path);
    if (!loaded.ok()) {
      std::cerr << core::format_error(loaded.error()) << "\n";
      return 1;
    }
    ClipRun c;
    c.id = id;
    c.source = std::move(*loaded);
    std::optional<pipeline::RetargetRun> limb_robust;  // this target's, for the lock's comparison
    for (size_t k = 0; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      auto target = pipeline::make_target_skeleton(c.source, v.target);
      if (!target.ok()) {
        std::cerr << core::format_error(target.error()) << "\n";
        return 1;
      }
      core::RetargetOptions options;
      options.method = v.method;
      options.ground_match = v.ground;
      auto run = pipeline::retarget_and_measure(c.source, *target, options);
      if (!run.ok()) {
        std::cerr << core::format_error(run.error()) << "\n";
        return 1;
      }
      core::RetargetStats stats =
          core::summarise_retarget({id, path, c.source.sha256, v.target, v.target}, options, c.source.clip.skeleton,
                                   c.source.legs, run->result, run->source_metrics, run->metrics,
                                   run->invariants.summary);
      c.source_metrics = stats.source;
      c.runs.emplace_back(v, std::move(stats));
      if (k % kPerTarget == kLimbRobust) limb_robust = std::move(*run);
      if (k % kPerTarget == kLock) c.lock[k / kPerTarget] = compare_lock(*limb_robust, *run, c.source.legs);
    }
    std::cerr << fmt::format("{}: {} frames, {} variants\n", id, c.source.clip.motion.num_frames, c.runs.size());
    clips.push_back(std::move(c));
  }

  std::string md;
  md += "# Results: lower-limb-vector retargeting on real CMU clips\n\n";
  md += "Generated by `footfall results --data " + a.data + " -o " + a.output +
        "` (tools/footfall/results.cpp); do not edit by hand. Every figure below is measured by that command.\n\n";
  md += "Clips: `cmu-bvh/{12_01,16_05,75_16,87_04}.bvh` (cgspeed BVH conversion of the CMU database) loaded "
        "by `pipeline::load_clip` (converter frames trimmed, metres, Y up, frame rate as `footfall inspect` "
        "reports it). 12_01 is a walk, 16_05 a broad jump (the nearest to the paper's long jump), 75_16 a jump "
        "kick, 87_04 a backflip; also 16_36 (run), 07_12 (brisk walk) and 05_20 (dance, whose source toe dips "
        "about 10 cm below its contact level in a few frames). Ground plane y = 0; default metric thresholds (docs/metrics.md): a frame is "
        "distorted when any of penetration (> 3 cm), floating (> 3 cm), sliding (> 0.25 m/s) or drift (> 5 cm) "
        "is flagged, judged against the scaled source so that only the distortion the retargeting introduced "
        "counts. Ground match: `paper` is Eq. 6 literally (minimum toe height over the clip), `robust` (the "
        "default) matches the 5th percentile (docs/method.md). Copy and root-scale have no step f.\n\n";

  md += "## The paper's Table 2 beside ours (target `paper-table1`: thigh 0.195 m, shin 0.341 m)\n\n";
  md += "| paper motion | frames | paper: this method | paper: spacetime | our clip | frames | copy | root-scale | "
        "limb-vector (paper) | limb-vector (robust) | contact-lock (robust) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  struct PaperRow { const char* motion; int frames; const char* ours; const char* spacetime; const char* clip; };
  const PaperRow paper_rows[] = {{"walk (Fig. 6)", 340, "no distortion shown", "-", "12_01"},
                                 {"long jump", 453, "8 (1.77 %)", "14 (3.09 %)", "16_05"},
                                 {"jump kick", 352, "4 (1.14 %)", "13 (3.69 %)", "75_16"},
                                 {"backflip", 426, "7 (1.64 %)", "16 (3.76 %)", "87_04"}};
  for (const PaperRow& p : paper_rows) {
    const ClipRun* c = nullptr;
    for (const ClipRun& r : clips) {
      if (r.id == p.clip) c = &r;
    }
    if (!c) continue;
    md += fmt::format("| {} | {} | {} | {} | {} | {} ", p.motion, p.frames, p.ours, p.spacetime, c->id,
                      c->source.clip.motion.num_frames);
    for (int k = 0; k < kPerTarget; ++k) md += "| " + share(c->runs[static_cast<size_t>(k)].second.retarget.distorted) + " ";
    md += "|\n";
  }
  {
    int met = 0, total = 0;
    std::string worst;
    double worst_share = -1.0;
    for (const ClipRun& c : clips) {
      if (!is_paper_clip(c.id)) continue;
      const core::MetricsSummary& m = c.runs[kLimbRobust].second.retarget;  // paper-table1, limb-vector, robust
      ++total;
      met += m.distorted.share <= 0.01 ? 1 : 0;
      if (m.distorted.share > worst_share) {
        worst_share = m.distorted.share;
        worst = c.id;
      }
    }
    md += fmt::format("\nGoal (limb-vector, default robust ground match, at most 1 % distorted frames): met on {} of {} "
                      "clips; the largest share is {:.2f} % ({}). Order limb-vector < root-scale < copy: ",
                      met, total, 100.0 * worst_share, worst);
    int ordered = 0;
    for (const ClipRun& c : clips) {
      if (!is_paper_clip(c.id)) continue;
      const int copy = c.runs[kCopy].second.retarget.distorted.frames,
                root = c.runs[kRootScale].second.retarget.distorted.frames,
                limb = c.runs[kLimbRobust].second.retarget.distorted.frames;
      ordered += (limb < root && root < copy) ? 1 : 0;
    }
    md += fmt::format("holds on {} of {} clips.\n", ordered, total);
  }
  md += "\nDistorted frames, count (share of the clip). The paper does not define a distorted frame numerically "
        "and used other clips of the same kinds of motion, so the comparison is of magnitude, not frame for "
        "frame.\n\n";

  for (const char* target : kTargets) {
    md += fmt::format("## Per category, target `{}`\n\n", target);
    md += "Frames flagged per category; a frame may carry several flags. `source` is the clip's own distortion "
          "against its own floor and contact levels (not counted in the retarget rows). The last two columns are "
          "the skating ratio and Skate again with their thresholds scaled to the body's leg length (by `scale`): "
          "the scaled source has the source's ratio and `scale` times its Skate.\n\n";
    md += "| clip | frames | method | scale | penetration | floating | sliding | drift | distorted | skating ratio "
          "| Penetrate mm | Float mm | Skate mm | skating ratio, leg-scaled | Skate mm, leg-scaled |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ClipRun& c : clips) {
      const int n = c.source.clip.motion.num_frames;
      md += fmt::format("| {} | {} | source | 1 | {} | {} |\n", c.id, n, flags_row(c.source_metrics),
                        published_row(c.source_metrics));
      for (const auto& [v, run] : c.runs) {
        if (v.target != target) continue;
        md += fmt::format("| {} | {} | {} | {:.4f} | {} | {} |\n", c.id, n, variant_name(v), run.scale,
                          flags_row(run.retarget), published_row(run.retarget));
      }
    }
    md += "\n";
  }

  md += "Ground match, paper vs robust (limb-vector, both targets): ";
  {
    std::string lines;
    for (const ClipRun& c : clips) {
      for (size_t k = kLimbPaper; k + 1 < c.runs.size(); k += kPerTarget) {  // limb-vector (paper, robust) pairs
        const core::RetargetStats& paper = c.runs[k].second;
        const core::RetargetStats& robust = c.runs[k + 1].second;
        if (paper.retarget.distorted.frames == robust.retarget.distorted.frames) continue;
        lines += fmt::format(
            "{} `{}`: paper {} frames (ground delta {:+.4f} m), robust {} ({:+.4f} m), the source's lowest toe tip "
            "{:.4f} m, its 5th percentile {:.4f} m; ",
            c.id, c.runs[k].first.target, paper.retarget.distorted.frames, paper.ground_delta_m,
            robust.retarget.distorted.frames, robust.ground_delta_m, paper.invariants.source_min_toe_height_m,
            source_toe_p5(c));
      }
    }
    md += lines.empty() ? "the same distorted counts on every clip.\n\n" : lines + "elsewhere the same counts.\n\n";
  }
  md += "Target `paper-table1` as core::proportion_preset builds it: thigh 0.195 m and shin 0.341 m on both "
        "sides, every other bone (pelvis, spine, arms, feet) scaled by the leg-length ratio. Root-scale therefore "
        "errs only through the changed thigh:shin split; a target that kept the source's pelvis and feet would "
        "put root-scale's feet several cm into the floor (docs/metrics.md, prototype table).\n\n";
  md += lock_section(clips);
  md += "## Invariants of limb-vector (reachable leg-frames)\n\n";
  md += "Direction error: angle between source and target leg vectors (hip to ankle); length ratio error: "
        "max |L'/L - scale|; foot error: angle between source and target ankle global orientations; lowest toe "
        "tip: minimum over the clip of the lower toe tip's height (Eq. 6 makes them equal under `paper`).\n\n";
  md += "| clip | target | ground | unreachable frames | direction max deg | incl. clamped legs | length ratio max err | foot max deg | "
        "lowest toe tip source m | target m | ground delta m |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ClipRun& c : clips) {
    for (const auto& [v, run] : c.runs) {
      if (v.method != core::RetargetMethod::LimbVector) continue;
      const core::InvariantSummary& s = run.invariants;
      md += fmt::format("| {} | {} | {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.4f} | {:.4f} | {:+.4f} |\n",
                        c.id, v.target, core::ground_match_name(v.ground), s.unreachable_frames,
                        s.max_direction_error_deg, s.max_direction_error_all_deg, s.max_length_ratio_error, s.max_foot_orientation_error_deg,
                        s.source_min_toe_height_m, s.target_min_toe_height_m, run.ground_delta_m);
    }
  }
  md += "\nUnreachable frames: frames where a leg had to be clamped (step d). With `paper-table1` both target legs "
        "are 0.536 m while CMU sources' legs differ by side (by 0.7 % on 12_01, 2.4 % on 87_04), and Eq. 1 takes the mean of both: a "
        "straight longer source leg then asks for slightly more than the target leg has. The clamp keeps the "
        "direction (see the column including clamped legs); the ankle ends a few mm short.\n";
  const core::Status s = io::write_file_atomic(a.output, md);
  if (!s.ok()) {
    std::cerr << core::format_error(s.error()) << "\n";
    return 1;
  }
  std::cout << md;
  return 0;
}

}  // namespace

static const Registrar kResults{
    "results", "Run the paper's experiment on CMU clips and write docs/results.md",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<ResultsArgs>();
      sub.add_option("--data", args->data, "The shared data folder (holds cmu-bvh/)")->required();
      sub.add_option("-o,--output", args->output, "Markdown file to write")->required();
      sub.add_option("--clips", args->clips, "Clip ids in DATA/cmu-bvh (default 12_01 16_05 75_16 87_04 16_36 07_12 05_20)");
      return [args]() -> int { return run_results(*args); };
    }};

}  // namespace footfall::cli
