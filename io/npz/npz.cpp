#include "io/npz/npz.h"

#include <cstdio>
#include <memory>
#include <set>
#include <vector>

#include <zip.h>

namespace footfall::io {
namespace {

// The zip format's earliest time, 1980-01-01 00:00:00, in MS-DOS form.
constexpr zip_uint16_t kDosTime = 0;
constexpr zip_uint16_t kDosDate = (0 << 9) | (1 << 5) | 1;

core::Error zip_failure(const char* what, const zip_error_t* error) {
  return core::make_error(core::ErrorCode::Internal, "", 0, 0,
                          std::string(".npz archive: ") + what + ": " + zip_error_strerror(const_cast<zip_error_t*>(error)));
}

struct ErrorGuard {
  zip_error_t error;
  ErrorGuard() { zip_error_init(&error); }
  ~ErrorGuard() { zip_error_fini(&error); }
};

struct SourceFree {
  void operator()(zip_source_t* s) const { zip_source_free(s); }
};
struct ArchiveDiscard {
  void operator()(zip_t* z) const { zip_discard(z); }
};

// The bytes an in-memory source holds after its archive was closed.
core::Result<std::string> source_bytes(zip_source_t* src) {
  if (zip_source_open(src) != 0) return zip_failure("reopening the buffer", zip_source_error(src));
  std::string out;
  if (zip_source_seek(src, 0, SEEK_END) == 0) {
    const zip_int64_t size = zip_source_tell(src);
    if (size >= 0 && zip_source_seek(src, 0, SEEK_SET) == 0) {
      out.resize(static_cast<std::size_t>(size));
      const zip_int64_t got = zip_source_read(src, out.data(), static_cast<zip_uint64_t>(size));
      if (got == size) {
        zip_source_close(src);
        return out;
      }
    }
  }
  core::Error e = zip_failure("reading the buffer", zip_source_error(src));
  zip_source_close(src);
  return e;
}

}  // namespace

core::Result<std::string> encode_npz(std::span<const NpyArray> arrays, NpzCompression compression) {
  std::set<std::string> names;
  for (const NpyArray& a : arrays) {
    if (a.name.empty() || !names.insert(a.name).second) {
      return core::make_error(core::ErrorCode::Internal, "", 0, 0,
                              ".npz archive: member name '" + a.name + "' is empty or given twice");
    }
  }
  // The members' bytes must live until the archive is closed: libzip reads them then.
  std::vector<std::string> members;
  members.reserve(arrays.size());
  for (const NpyArray& a : arrays) members.push_back(encode_npy(a));

  ErrorGuard guard;
  std::unique_ptr<zip_source_t, SourceFree> buffer(zip_source_buffer_create(nullptr, 0, 0, &guard.error));
  if (!buffer) return zip_failure("creating the buffer", &guard.error);
  std::unique_ptr<zip_t, ArchiveDiscard> archive(zip_open_from_source(buffer.get(), ZIP_TRUNCATE, &guard.error));
  if (!archive) return zip_failure("opening the archive", &guard.error);
  zip_source_keep(buffer.get());  // the archive releases its reference on close; ours stays

  const zip_int32_t method = compression == NpzCompression::Deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE;
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    zip_source_t* member = zip_source_buffer(archive.get(), members[i].data(), members[i].size(), 0);
    if (!member) return zip_failure("adding a member", zip_get_error(archive.get()));
    const std::string name = arrays[i].name + ".npy";
    const zip_int64_t index = zip_file_add(archive.get(), name.c_str(), member, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(member);
      return zip_failure("adding a member", zip_get_error(archive.get()));
    }
    const auto idx = static_cast<zip_uint64_t>(index);
    if (zip_set_file_compression(archive.get(), idx, method, 0) != 0 ||
        zip_file_set_dostime(archive.get(), idx, kDosTime, kDosDate, 0) != 0) {
      return zip_failure("setting a member's compression or time", zip_get_error(archive.get()));
    }
  }
  if (zip_close(archive.get()) != 0) return zip_failure("writing the archive", zip_get_error(archive.get()));
  archive.release();  // closed: zip_close freed it
  return source_bytes(buffer.get());
}

}  // namespace footfall::io
