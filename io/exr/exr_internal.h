// Internal to footfall_io: the OpenEXR plumbing the EXR writers share. Includes OpenEXR
// headers, so nothing outside io/exr/*.cpp may include it.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfPixelType.h>

#include "core/error.h"
#include "io/exr/exr_options.h"

namespace footfall::io::exr_detail {

Imf::Compression to_imf(ExrCompression c);
Imf::PixelType to_imf(ExrPixelType p);
// False for compressions we do not offer (lossy ones).
bool from_imf(Imf::Compression c, ExrCompression* out);

// An Imf::OStream into a growing std::string. No global state.
class MemoryOStream final : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("<memory>") {}
  void write(const char c[], int n) override;
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
  uint64_t pos_ = 0;
};

// One part to write: its header (complete, with name and type for multi-part files) and a
// source of pixels. Lines are written in blocks of block_lines (0 = all at once): for each
// block, lines(first, count) returns a frame buffer covering data-window lines
// [min.y + first, min.y + first + count). The buffer behind it may be reused for the next
// block: OpenEXR has copied the pixels when writePixels returns. Blocks keep the memory
// per writer small (a few hundred KB) whatever the clip length.
struct PartToWrite {
  Imf::Header header;
  int height = 0;
  int block_lines = 0;
  std::function<Imf::FrameBuffer(int first, int count)> lines;
};

// ZIP and ZIPS by libdeflate (exr_deflate.cpp): true when every part of wanted is ZIP, ZIPS
// or NONE and at least one is ZIP or ZIPS.
bool deflate_applies(std::span<const Imf::Compression> wanted);
// An empty buffer for the uncompressed file, with the capacity the thread's last one had.
std::string take_uncompressed_buffer();
// The file `uncompressed` (every part NONE, as OpenEXR wrote it) with part i compressed as
// wanted[i] (ZIP, ZIPS or NONE), every attribute unchanged; the buffer is kept for the
// thread's next file. Errors: Io with path as file.
core::Result<std::string> deflate_zip_parts(const std::string& path, std::string&& uncompressed,
                                            std::span<const Imf::Compression> wanted);

// Encodes the parts into memory. ZIP and ZIPS parts are compressed by libdeflate, in the
// same format as OpenEXR's own (any reader inflates them), about 3x faster. Catches every exception; errors are Io with path as file.
core::Result<std::string> encode_parts(const std::string& path, std::vector<PartToWrite>& parts,
                                       const ExrOptions& options);
// Writes the parts to path via a temporary name and a rename, as options.write_via says.
core::Status write_parts(const std::string& path, std::vector<PartToWrite>& parts,
                         const ExrOptions& options);

}  // namespace footfall::io::exr_detail
