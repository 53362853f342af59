// ZIP and ZIPS chunks compressed by libdeflate instead of OpenEXR's own zlib call.
//
// On float32 motion data zlib is about 30 MB/s at any level and libdeflate's level 1 about
// 85 MB/s for the same file size (docs/formats.md, section 4), and OpenEXR 3.1 offers no way
// to replace its compressor from the C++ API. So the parts are first written uncompressed
// by OpenEXR (a memory copy), then OpenEXR Core writes the final file: every attribute is
// copied from the uncompressed file by exr_copy_unset_attributes, the compression is set
// to ZIP or ZIPS, and each chunk goes in through exr_write_scanline_chunk, compressed here.
// What is done by hand is only the ZIP chunk transform of the OpenEXR file format (bytes
// split into even and odd halves, then a byte-wise delta predictor) and the call to
// libdeflate's zlib-format encoder; any OpenEXR reader inflates the result.
#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <libdeflate.h>
#include <OpenEXR/openexr.h>

#include "io/exr/exr_internal.h"

namespace footfall::io::exr_detail {
namespace {

constexpr int kDeflateLevel = 1;

struct MemoryIn {
  std::string_view bytes;
};

int64_t read_memory(exr_const_context_t, void* user, void* buffer, uint64_t size, uint64_t offset,
                    exr_stream_error_func_ptr_t) {
  const auto* in = static_cast<const MemoryIn*>(user);
  if (offset >= in->bytes.size()) return 0;
  const uint64_t n = std::min<uint64_t>(size, in->bytes.size() - offset);
  std::memcpy(buffer, in->bytes.data() + offset, n);
  return static_cast<int64_t>(n);
}

int64_t size_memory(exr_const_context_t, void* user) {
  return static_cast<int64_t>(static_cast<const MemoryIn*>(user)->bytes.size());
}

int64_t write_memory(exr_const_context_t, void* user, const void* buffer, uint64_t size, uint64_t offset,
                     exr_stream_error_func_ptr_t) {
  auto* out = static_cast<std::string*>(user);
  const char* bytes = static_cast<const char*>(buffer);
  if (offset == out->size()) {
    out->append(bytes, static_cast<size_t>(size));  // the usual case: no zero-filling first
  } else {
    // The chunk offset tables, filled in at the end.
    const size_t end = static_cast<size_t>(offset + size);
    if (end > out->size()) out->resize(end);
    std::memcpy(out->data() + offset, bytes, static_cast<size_t>(size));
  }
  return static_cast<int64_t>(size);
}

std::string core_message(exr_result_t rv) { return exr_get_error_code_as_string(rv); }

struct ContextDeleter {
  void operator()(exr_context_t c) const { exr_finish(&c); }
};
using Context = std::unique_ptr<std::remove_pointer_t<exr_context_t>, ContextDeleter>;

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// OpenEXR's ZIP chunk transform (the file format's, as in OpenEXR's internal_zip.c): the
// bytes split into the even ones followed by the odd ones, then each byte replaced by its
// difference from the one before it in that order, plus 128. Fused into one pass over each
// half (the loops vectorise).
void zip_transform(const uint8_t* raw, size_t n, uint8_t* out) {
  if (n == 0) return;
  const size_t h = (n + 1) / 2;  // even bytes; n / 2 odd bytes follow them
  out[0] = raw[0];
  for (size_t k = 1; k < h; ++k) out[k] = static_cast<uint8_t>(raw[2 * k] - raw[2 * k - 2] + 128);
  if (n < 2) return;
  out[h] = static_cast<uint8_t>(raw[1] - raw[2 * h - 2] + 128);
  uint8_t* odd = out + h;
  for (size_t k = 1; k < n / 2; ++k) odd[k] = static_cast<uint8_t>(raw[2 * k + 1] - raw[2 * k - 1] + 128);
}

// Buffers reused by every file a thread compresses: fresh multi-megabyte buffers per file
// cost more in page faults than the copies into them (perf: 11 % of a tensor run). A
// buffer that grew past kKeepBytes is released after the file, so one long clip does not
// pin its size for the rest of the run.
constexpr size_t kKeepBytes = size_t{64} << 20;

struct Scratch {
  std::string uncompressed, out;
  std::vector<uint8_t> raw, transformed, packed;
  std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor;

  void trim() {
    if (uncompressed.capacity() > kKeepBytes) std::string().swap(uncompressed);
    if (out.capacity() > kKeepBytes) std::string().swap(out);
    for (auto* v : {&raw, &transformed, &packed}) {
      if (v->capacity() > kKeepBytes) std::vector<uint8_t>().swap(*v);
    }
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

exr_compression_t to_core(Imf::Compression c) {
  switch (c) {
    case Imf::ZIP_COMPRESSION: return EXR_COMPRESSION_ZIP;
    case Imf::ZIPS_COMPRESSION: return EXR_COMPRESSION_ZIPS;
    default: return EXR_COMPRESSION_NONE;
  }
}

}  // namespace

std::string take_uncompressed_buffer() {
  std::string b = std::move(scratch().uncompressed);
  b.clear();
  return b;
}

bool deflate_applies(std::span<const Imf::Compression> wanted) {
  bool any = false;
  for (const Imf::Compression c : wanted) {
    if (c == Imf::ZIP_COMPRESSION || c == Imf::ZIPS_COMPRESSION) {
      any = true;
    } else if (c != Imf::NO_COMPRESSION) {
      return false;
    }
  }
  return any;
}

core::Result<std::string> deflate_zip_parts(const std::string& path, std::string&& uncompressed_file,
                                            std::span<const Imf::Compression> wanted) {
  Scratch& buffers = scratch();
  buffers.uncompressed = std::move(uncompressed_file);
  struct Trim {
    Scratch& s;
    ~Trim() { s.trim(); }
  } trim{buffers};
  const std::string_view uncompressed = buffers.uncompressed;
  const auto fail = [&](const std::string& what) {
    return core::make_error(core::ErrorCode::Io, path, 0, 0, "cannot write OpenEXR file: " + what);
  };
  MemoryIn in{uncompressed};
  exr_context_initializer_t rinit = EXR_DEFAULT_CONTEXT_INITIALIZER;
  rinit.user_data = &in;
  rinit.read_fn = &read_memory;
  rinit.size_fn = &size_memory;
  rinit.error_handler_fn = [](exr_const_context_t, exr_result_t, const char*) {};
  exr_context_t raw_read = nullptr;
  exr_result_t rv = exr_start_read(&raw_read, "<memory>", &rinit);
  Context reader(raw_read);
  if (rv != EXR_ERR_SUCCESS) return fail("re-reading the uncompressed file: " + core_message(rv));
  int count = 0;
  exr_get_count(reader.get(), &count);
  if (count != static_cast<int>(wanted.size())) return fail("part count changed while compressing");

  std::string& out = buffers.out;
  out.clear();
  exr_context_initializer_t winit = EXR_DEFAULT_CONTEXT_INITIALIZER;
  winit.user_data = &out;
  winit.write_fn = &write_memory;
  winit.error_handler_fn = rinit.error_handler_fn;
  exr_context_t raw_write = nullptr;
  rv = exr_start_write(&raw_write, "<memory>", EXR_WRITE_FILE_DIRECTLY, &winit);
  Context writer(raw_write);
  if (rv != EXR_ERR_SUCCESS) return fail(core_message(rv));

  for (int p = 0; p < count; ++p) {
    const char* name = nullptr;
    exr_get_name(reader.get(), p, &name);
    exr_storage_t storage;
    exr_get_storage(reader.get(), p, &storage);
    if (storage != EXR_STORAGE_SCANLINE) return fail("only scanline parts can be compressed this way");
    int index = 0;
    if ((rv = exr_add_part(writer.get(), name, storage, &index)) != EXR_ERR_SUCCESS ||
        (rv = exr_set_compression(writer.get(), index, to_core(wanted[static_cast<size_t>(p)]))) != EXR_ERR_SUCCESS ||
        (rv = exr_copy_unset_attributes(writer.get(), index, reader.get(), p)) != EXR_ERR_SUCCESS) {
      return fail(core_message(rv));
    }
  }
  if ((rv = exr_write_header(writer.get())) != EXR_ERR_SUCCESS) return fail(core_message(rv));

  if (!buffers.compressor) buffers.compressor.reset(libdeflate_alloc_compressor(kDeflateLevel));
  libdeflate_compressor* compressor = buffers.compressor.get();
  if (!compressor) return fail("out of memory for the compressor");
  std::vector<uint8_t>& raw = buffers.raw;
  std::vector<uint8_t>& transformed = buffers.transformed;
  std::vector<uint8_t>& packed = buffers.packed;
  for (int p = 0; p < count; ++p) {
    exr_attr_box2i_t dw;
    int lines = 0;
    exr_get_data_window(reader.get(), p, &dw);
    exr_get_scanlines_per_chunk(writer.get(), p, &lines);
    const bool zip = wanted[static_cast<size_t>(p)] != Imf::NO_COMPRESSION;
    // The uncompressed file has one scanline per chunk; a ZIP chunk holds `lines` of them,
    // one after the other, as the uncompressed chunk layout is scanline by scanline.
    for (int y = dw.min.y; y <= dw.max.y; y += lines) {
      raw.clear();
      for (int line = y; line < std::min(y + lines, dw.max.y + 1); ++line) {
        exr_chunk_info_t chunk;
        if ((rv = exr_read_scanline_chunk_info(reader.get(), p, line, &chunk)) != EXR_ERR_SUCCESS) {
          return fail("re-reading the uncompressed file: " + core_message(rv));
        }
        if (chunk.packed_size != chunk.unpacked_size) return fail("a chunk of the uncompressed file is compressed");
        const size_t at = raw.size();
        raw.resize(at + chunk.packed_size);
        if ((rv = exr_read_chunk(reader.get(), p, &chunk, raw.data() + at)) != EXR_ERR_SUCCESS) {
          return fail("re-reading the uncompressed file: " + core_message(rv));
        }
      }
      const void* data = raw.data();
      size_t size = raw.size();
      if (zip && !raw.empty()) {
        transformed.resize(raw.size());
        zip_transform(raw.data(), raw.size(), transformed.data());
        packed.resize(libdeflate_zlib_compress_bound(compressor, transformed.size()));
        const size_t n = libdeflate_zlib_compress(compressor, transformed.data(), transformed.size(),
                                                  packed.data(), packed.size());
        // As OpenEXR does: a chunk that does not shrink is stored as it is (readers tell
        // by its size equal to the uncompressed size).
        if (n > 0 && n < raw.size()) {
          data = packed.data();
          size = n;
        }
      }
      if ((rv = exr_write_scanline_chunk(writer.get(), p, y, data, size)) != EXR_ERR_SUCCESS) {
        return fail(core_message(rv));
      }
    }
  }
  exr_context_t done = writer.release();
  if ((rv = exr_finish(&done)) != EXR_ERR_SUCCESS) return fail(exr_get_error_code_as_string(rv));
  return std::string(out);  // sized to the file, not to the buffer
}

}  // namespace footfall::io::exr_detail
