#include "io/exr/exr_options.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfThreading.h>

#include "core/ascii.h"
#include "io/exr/exr_internal.h"
#include "io/file_bytes.h"

namespace footfall::io {

std::string_view exr_compression_name(ExrCompression c) { return core::enum_name<ExrCompression>(kExrCompressionNames, c); }

bool parse_exr_compression(std::string_view text, ExrCompression* out) {
  const auto c = core::parse_enum<ExrCompression>(kExrCompressionNames, core::ascii_lowercase(text));
  if (c) *out = *c;
  return c.has_value();
}

core::Status set_exr_global_thread_count(int count) {
  if (count < 0) {
    return core::make_error(core::ErrorCode::InvalidArgument, "", 0, 0,
                            "OpenEXR thread count must be >= 0, got " + std::to_string(count));
  }
  try {
    Imf::setGlobalThreadCount(count);
  } catch (const std::exception& e) {
    return core::make_error(core::ErrorCode::Internal, "", 0, 0,
                            std::string("cannot set OpenEXR thread count: ") + e.what());
  }
  return core::Ok{};
}

int exr_global_thread_count() { return Imf::globalThreadCount(); }

namespace exr_detail {

Imf::Compression to_imf(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

Imf::PixelType to_imf(ExrPixelType p) {
  return p == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
}

bool from_imf(Imf::Compression c, ExrCompression* out) {
  switch (c) {
    case Imf::NO_COMPRESSION: *out = ExrCompression::None; return true;
    case Imf::RLE_COMPRESSION: *out = ExrCompression::Rle; return true;
    case Imf::ZIPS_COMPRESSION: *out = ExrCompression::Zips; return true;
    case Imf::ZIP_COMPRESSION: *out = ExrCompression::Zip; return true;
    case Imf::PIZ_COMPRESSION: *out = ExrCompression::Piz; return true;
    default: return false;
  }
}

void MemoryOStream::write(const char c[], int n) {
  if (n <= 0) return;
  const size_t count = static_cast<size_t>(n);
  const size_t pos = static_cast<size_t>(pos_);
  if (pos == bytes_.size()) {
    // The usual case, appending: no zero-filling first.
    bytes_.append(c, count);
  } else {
    // OpenEXR seeks back to fill in the chunk offset table.
    if (pos + count > bytes_.size()) bytes_.resize(pos + count);
    std::memcpy(bytes_.data() + pos, c, count);
  }
  pos_ = pos + count;
}

namespace {

// Feeds a part's pixels to an open file (Imf::OutputFile or Imf::OutputPart) block by block.
template <typename Out>
void write_lines(Out& out, PartToWrite& part) {
  const int block = part.block_lines > 0 ? part.block_lines : part.height;
  for (int first = 0; first < part.height; first += block) {
    const int count = std::min(block, part.height - first);
    out.setFrameBuffer(part.lines(first, count));
    out.writePixels(count);
  }
}

template <typename Target>
void write_all(Target&& target, std::vector<PartToWrite>& parts, int threads) {
  if (parts.size() == 1) {
    // A plain single-part file: the widest viewer support.
    Imf::OutputFile file(target, parts[0].header, threads);
    write_lines(file, parts[0]);
    return;
  }
  std::vector<Imf::Header> headers;
  headers.reserve(parts.size());
  for (const auto& p : parts) headers.push_back(p.header);
  Imf::MultiPartOutputFile file(target, headers.data(), static_cast<int>(headers.size()), false,
                                threads);
  for (size_t i = 0; i < parts.size(); ++i) {
    Imf::OutputPart out(file, static_cast<int>(i));
    write_lines(out, parts[i]);
  }
}

core::Error io_error(const std::string& path, const std::string& what) {
  return core::make_error(core::ErrorCode::Io, path, 0, 0, "cannot write OpenEXR file: " + what);
}

}  // namespace

core::Result<std::string> encode_parts(const std::string& path, std::vector<PartToWrite>& parts,
                                       const ExrOptions& options) {
  try {
    std::vector<Imf::Compression> wanted;
    for (const auto& p : parts) wanted.push_back(p.header.compression());
    const bool deflate = deflate_applies(wanted);
    MemoryOStream stream;
    if (deflate) {
      stream.bytes() = take_uncompressed_buffer();
      for (auto& p : parts) p.header.compression() = Imf::NO_COMPRESSION;
    }
    // Reserve what the pixels take uncompressed, plus headers and offset tables: one
    // allocation instead of a chain of doublings and copies.
    size_t estimate = 64 * 1024;
    for (const auto& p : parts) {
      const Imath::Box2i& w = p.header.dataWindow();
      const size_t pixels = static_cast<size_t>(w.max.x - w.min.x + 1) * static_cast<size_t>(w.max.y - w.min.y + 1);
      size_t bytes_per_pixel = 0;
      for (auto it = p.header.channels().begin(); it != p.header.channels().end(); ++it) {
        bytes_per_pixel += it.channel().type == Imf::HALF ? 2 : 4;
      }
      estimate += pixels * bytes_per_pixel + static_cast<size_t>(p.height) * 16;
    }
    stream.bytes().reserve(estimate);
    write_all(static_cast<Imf::OStream&>(stream), parts, std::max(0, options.threads));
    if (!deflate) return std::move(stream.bytes());
    for (size_t i = 0; i < parts.size(); ++i) parts[i].header.compression() = wanted[i];
    return deflate_zip_parts(path, std::move(stream.bytes()), wanted);
  } catch (const std::exception& e) {
    return io_error(path, e.what());
  } catch (...) {
    return io_error(path, "unknown exception");
  }
}

core::Status write_parts(const std::string& path, std::vector<PartToWrite>& parts,
                         const ExrOptions& options) {
  std::vector<Imf::Compression> wanted;
  for (const auto& p : parts) wanted.push_back(p.header.compression());
  // ZIP by libdeflate needs the whole file in memory (encode_parts).
  if (options.write_via == ExrWriteVia::Memory || deflate_applies(wanted)) {
    auto bytes = encode_parts(path, parts, options);
    if (!bytes.ok()) return bytes.error();
    return write_file_atomic(path, bytes.value());
  }
  return write_file_via_temp(path, [&](const std::string& tmp) -> core::Status {
    try {
      write_all(tmp.c_str(), parts, std::max(0, options.threads));
    } catch (const std::exception& e) {
      return io_error(path, e.what());
    } catch (...) {
      return io_error(path, "unknown exception");
    }
    return core::Ok{};
  });
}

}  // namespace exr_detail
}  // namespace footfall::io
