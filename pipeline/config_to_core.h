// Clip settings of a config (pipeline/config.h) as the loader's options. Everything else
// in a config is already core's or io's own type (segments, presets, samples, methods,
// ground match, metric thresholds, EXR options): nothing else is mapped.
#pragma once

#include "pipeline/config.h"
#include "pipeline/load_clip.h"

namespace footfall::pipeline {

// LoadOptions for a clip with these resolved settings (resolve_clip_settings). The known
// CMU frame-rate header issues stay applied unless `fps` is set.
LoadOptions to_load_options(const ClipSettings& settings);

}  // namespace footfall::pipeline
