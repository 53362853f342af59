#include "tools/footfall/report.h"

#include <fmt/format.h>

namespace footfall::cli {
namespace {

std::string flag_text(const char* name, const core::FlagStats& f) {
  return fmt::format("{} {} ({:.2f} %)", name, f.frames, 100.0 * f.share);
}

}  // namespace

std::string metrics_text(const core::MetricsSummary& m, const std::string& indent) {
  std::string out;
  out += fmt::format("{}frames {}, scale {:.4f}\n", indent, m.num_frames, m.scale);
  out += fmt::format("{}{}; {}; {}; {}\n", indent, flag_text("penetration", m.penetration),
                     flag_text("floating", m.floating), flag_text("sliding", m.sliding), flag_text("drift", m.drift));
  out += fmt::format("{}{}\n", indent, flag_text("distorted", m.distorted));
  out += fmt::format("{}max: penetration {:.4f} m, floating {:.4f} m, sliding {:.3f} m/s, drift {:.4f} m\n", indent,
                     m.penetration_m.max, m.floating_m.max, m.sliding_m_s.max, m.drift_m.max);
  out += fmt::format("{}published: foot-skating ratio {:.3f}; PhysDiff Penetrate {:.1f} mm, Float {:.1f} mm, "
                     "Skate {:.2f} mm, Phys-Err {:.1f} mm\n",
                     indent, m.published.foot_skating_ratio, m.published.penetrate_mm, m.published.float_mm,
                     m.published.skate_mm, m.published.phys_err_mm);
  if (m.root_path_ratio || m.foot_path_ratio) {
    out += fmt::format("{}path ratio: root {}, feet {}\n", indent,
                       m.root_path_ratio ? fmt::format("{:.4f}", *m.root_path_ratio) : "-",
                       m.foot_path_ratio ? fmt::format("{:.4f}", *m.foot_path_ratio) : "-");
  }
  return out;
}

std::string invariants_text(const core::InvariantSummary& s, const std::string& indent) {
  return fmt::format(
      "{}unreachable frames {} of {}; reachable legs: direction error max {:.2e} deg, |length ratio - scale| max "
      "{:.2e}, foot orientation error max {:.2e} deg\n{}lowest toe tip: source {:.4f} m, target {:.4f} m\n",
      indent, s.unreachable_frames, s.frames, s.max_direction_error_deg, s.max_length_ratio_error,
      s.max_foot_orientation_error_deg, indent, s.source_min_toe_height_m, s.target_min_toe_height_m);
}

}  // namespace footfall::cli
