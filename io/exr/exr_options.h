// Options shared by Footfall's OpenEXR writers (motion tensor, trajectory image).
//
// Thread safety: the writers keep no global state and may be called from many threads at
// once, each writing its own file. OpenEXR itself has one process-wide worker pool
// (Imf::setGlobalThreadCount); the writers never change it. ExrOptions::threads is only the
// number of line buffers a file keeps in flight for that pool. See docs/formats.md for the
// measured effect of the pool size.
#pragma once

#include <string_view>

#include "core/error.h"
#include "core/schema.h"

namespace footfall::io {

// Sample type of the pixels. Half keeps about 3 significant digits (relative error below
// 2^-11 = 4.9e-4); Float is exact for the float32 value written.
enum class ExrPixelType { Float, Half };

// Lossless OpenEXR compressions only (the lossy ones would change the data).
enum class ExrCompression { None, Rle, Zips, Zip, Piz };

// Spellings (configs `outputs.exr`, --help): float | half; none rle zips zip piz.
inline constexpr core::EnumName<ExrPixelType> kExrPixelTypeNames[] = {{ExrPixelType::Float, "float"},
                                                                      {ExrPixelType::Half, "half"}};
inline constexpr core::EnumName<ExrCompression> kExrCompressionNames[] = {
    {ExrCompression::None, "none"}, {ExrCompression::Rle, "rle"}, {ExrCompression::Zips, "zips"},
    {ExrCompression::Zip, "zip"},   {ExrCompression::Piz, "piz"}};

// How the file reaches the disk. Both write to a temporary name in the target's folder and
// rename it into place, so a killed run never leaves a file that looks finished.
enum class ExrWriteVia {
  TempFile,  // OpenEXR streams into the temporary file, then rename (default: faster, and
             // memory stays at one pixel block; docs/formats.md has the measurements).
             // ZIP and ZIPS files are always encoded in memory (libdeflate, exr_internal.h).
  Memory,    // encode the whole file into memory, then write_file_atomic
};

struct ExrOptions {
  ExrPixelType pixel = ExrPixelType::Float;
  // None: on float32 motion data ZIP saves ~7 % of the file for ~9x the encoding time
  // (docs/formats.md, section 4). With ExrPixelType::Half, choose Zip (34 % smaller).
  ExrCompression compression = ExrCompression::None;
  // Line buffers in flight for OpenEXR's global pool; 0 = encode on the calling thread
  // (with an empty pool every file is encoded on the calling thread anyway).
  int threads = 0;
  ExrWriteVia write_via = ExrWriteVia::TempFile;
};

// "none", "rle", "zips", "zip", "piz".
std::string_view exr_compression_name(ExrCompression c);
// Parses the names above (case-insensitive); false on anything else.
bool parse_exr_compression(std::string_view text, ExrCompression* out);

// Sets OpenEXR's process-wide worker pool to count threads (0 = none: each file is
// encoded on the thread that writes it). Global state: call it once at start-up, before
// any writer runs, never while writers are running. Errors: InvalidArgument for count < 0.
core::Status set_exr_global_thread_count(int count);
// Current size of OpenEXR's process-wide pool.
int exr_global_thread_count();

}  // namespace footfall::io
