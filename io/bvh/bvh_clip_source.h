// The BVH format as a ClipSource (io/clip_source.h): .bvh files, read by parse_bvh.
#pragma once

#include "io/clip_source.h"

namespace footfall::io {

const ClipSource& bvh_clip_source();

}  // namespace footfall::io
