#include "io/exr/exr_multipart.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <memory>
#include <set>

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTiledInputPart.h>
#include <OpenEXR/ImfTiledOutputPart.h>

#include "io/exr/exr_internal.h"
#include "io/file_bytes.h"

namespace footfall::io {
namespace {

using core::ErrorCode;
using core::make_error;

// An Imf::IStream over bytes the caller owns; memory-mapped, so OpenEXR reads the chunks in
// place instead of copying them into its own buffers first.
class MemoryIStream final : public Imf::IStream {
 public:
  explicit MemoryIStream(std::string_view bytes) : Imf::IStream("<memory>"), bytes_(bytes) {}
  bool isMemoryMapped() const override { return true; }
  bool read(char c[], int n) override {
    std::memcpy(c, take(n), static_cast<size_t>(n));
    return pos_ < bytes_.size();
  }
  char* readMemoryMapped(int n) override { return const_cast<char*>(take(n)); }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  const char* take(int n) {
    if (n < 0 || pos_ > bytes_.size() || static_cast<uint64_t>(n) > bytes_.size() - pos_) {
      throw std::runtime_error("unexpected end of file");
    }
    const char* p = bytes_.data() + pos_;
    pos_ += static_cast<uint64_t>(n);
    return p;
  }
  std::string_view bytes_;
  uint64_t pos_ = 0;
};

// Errors of the assembly name the input by its prefix; the file is the caller's to name.
core::Error bad(ErrorCode code, std::string_view prefix, const std::string& m) {
  return make_error(code, "", 0, 0, "part prefix '" + std::string(prefix) + "': " + m);
}

bool printable(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
}

core::Result<std::string> assemble_throwing(std::span<const NamedExr> items) {
  std::set<std::string_view> prefixes;
  for (const NamedExr& item : items) {
    if (item.prefix.empty()) return make_error(ErrorCode::InvalidArgument, "", 0, 0, "a part prefix is empty");
    if (!printable(item.prefix)) {
      return bad(ErrorCode::InvalidArgument, item.prefix, "has a character outside printable ASCII");
    }
    if (!prefixes.insert(item.prefix).second) return bad(ErrorCode::InvalidArgument, item.prefix, "appears twice");
  }
  std::vector<std::unique_ptr<MemoryIStream>> streams;
  std::vector<std::unique_ptr<Imf::MultiPartInputFile>> inputs;
  std::vector<Imf::Header> headers;
  std::set<std::string> names;
  Imath::Box2i display;  // empty until the first part
  for (const NamedExr& item : items) {
    streams.push_back(std::make_unique<MemoryIStream>(item.bytes));
    try {
      inputs.push_back(std::make_unique<Imf::MultiPartInputFile>(*streams.back(), 0));
    } catch (const std::exception& e) {
      return bad(ErrorCode::Io, item.prefix, std::string("not a readable OpenEXR file: ") + e.what());
    }
    const Imf::MultiPartInputFile& in = *inputs.back();
    for (int p = 0; p < in.parts(); ++p) {
      Imf::Header h = in.header(p);
      if (!h.hasType()) h.setType(h.hasTileDescription() ? Imf::TILEDIMAGE : Imf::SCANLINEIMAGE);
      if (h.type() != Imf::SCANLINEIMAGE && h.type() != Imf::TILEDIMAGE) {
        return bad(ErrorCode::Io, item.prefix, "part " + std::to_string(p) + " is deep; only flat images are assembled");
      }
      const std::string name = h.hasName() ? item.prefix + "/" + h.name() : item.prefix;
      if (!names.insert(name).second) {
        return bad(ErrorCode::InvalidArgument, item.prefix, "two parts would be named '" + name + "'");
      }
      h.setName(name);
      display.extendBy(h.displayWindow());
      headers.push_back(std::move(h));
    }
  }
  if (headers.empty()) return make_error(ErrorCode::InvalidArgument, "", 0, 0, "no parts to assemble");
  for (Imf::Header& h : headers) h.displayWindow() = display;

  exr_detail::MemoryOStream out;
  size_t total = 0;
  for (const NamedExr& item : items) total += item.bytes.size();
  out.bytes().reserve(total + headers.size() * 64 + 4096);
  {
    // overrideSharedAttributes = false: disagreeing shared attributes are an error, not
    // silently replaced by the first part's.
    Imf::MultiPartOutputFile file(out, headers.data(), static_cast<int>(headers.size()), false, 0);
    int index = 0;
    for (size_t i = 0; i < inputs.size(); ++i) {
      Imf::MultiPartInputFile& in = *inputs[i];
      for (int p = 0; p < in.parts(); ++p, ++index) {
        if (headers[static_cast<size_t>(index)].type() == Imf::TILEDIMAGE) {
          Imf::TiledInputPart src(in, p);
          Imf::TiledOutputPart dst(file, index);
          dst.copyPixels(src);
        } else {
          Imf::InputPart src(in, p);
          Imf::OutputPart dst(file, index);
          dst.copyPixels(src);
        }
      }
    }
  }
  return std::move(out.bytes());
}

}  // namespace

core::Result<std::string> assemble_multipart_exr(std::span<const NamedExr> parts) {
  try {
    return assemble_throwing(parts);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Io, "", 0, 0, std::string("cannot assemble the OpenEXR parts: ") + e.what());
  } catch (...) {
    return make_error(ErrorCode::Io, "", 0, 0, "cannot assemble the OpenEXR parts: unknown exception");
  }
}

core::Status write_multipart_exr(const std::string& path, std::span<const NamedExr> parts) {
  auto bytes = assemble_multipart_exr(parts);
  if (!bytes.ok()) {
    core::Error e = bytes.error();
    e.file = path;
    return e;
  }
  return write_file_atomic(path, bytes.value());
}

core::Result<std::vector<std::string>> list_exr_parts(const std::string& path) {
  try {
    Imf::MultiPartInputFile file(path.c_str(), 0);
    std::vector<std::string> names;
    for (int p = 0; p < file.parts(); ++p) {
      const Imf::Header& h = file.header(p);
      names.push_back(h.hasName() ? h.name() : std::string());
    }
    return names;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Io, path, 0, 0, std::string("cannot read OpenEXR file: ") + e.what());
  } catch (...) {
    return make_error(ErrorCode::Io, path, 0, 0, "cannot read OpenEXR file: unknown exception");
  }
}

}  // namespace footfall::io
