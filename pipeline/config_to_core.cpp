#include "pipeline/config_to_core.h"

namespace footfall::pipeline {

LoadOptions to_load_options(const ClipSettings& settings) {
  LoadOptions o;
  o.skeleton_path = settings.asf_skeleton;
  o.normalise.unit_m = settings.unit_m;
  o.normalise.up_axis = settings.up_axis;
  o.fps = settings.fps;
  o.joint_map = settings.joint_map;
  o.trim_frames = settings.trim_converter_frames;
  o.translation = settings.translation;
  return o;
}

}  // namespace footfall::pipeline
