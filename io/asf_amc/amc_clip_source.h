// CMU ASF/AMC as a ClipSource (io/clip_source.h): .amc motion files, each read with its
// ASF skeleton (named explicitly, else found by the CMU layout: find_asf_for_amc).
#pragma once

#include "io/clip_source.h"

namespace footfall::io {

const ClipSource& amc_clip_source();

}  // namespace footfall::io
