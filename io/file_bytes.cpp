#include "io/file_bytes.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <system_error>

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

// strerror's text for err; called with errno saved right after the failing call, before
// any other call can change it.
std::string errno_text(int err) { return std::generic_category().message(err); }

core::Error io_error(const std::string& path, std::string message) {
  return core::make_error(core::ErrorCode::Io, path, 0, 0, std::move(message));
}

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

constexpr std::string_view kTempMark = ".tmp-";
constexpr std::uint64_t kTempRange = 1000000000ULL;  // 1 to 9 digits

// Writes all of bytes to fd. Returns 0, or the errno of the write that failed.
int write_fully(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      return err;
    }
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

fs::path temp_name(const fs::path& target) {
  thread_local std::mt19937_64 rng{std::random_device{}()};
  return target.parent_path() /
         (target.filename().string() + std::string(kTempMark) + std::to_string(rng() % kTempRange));
}

}  // namespace

core::Result<std::string> read_file_bytes(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return core::make_error(core::ErrorCode::Io, path, 0, 0, "is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return core::make_error(core::ErrorCode::Io, path, 0, 0,
                            std::string("cannot open file: ") + std::strerror(errno));
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return core::make_error(core::ErrorCode::Io, path, 0, 0, "cannot determine file size");
  if (static_cast<std::uint64_t>(size) > max_bytes) {
    return core::make_error(core::ErrorCode::TooLarge, path, 0, 0,
                            "file is " + std::to_string(size) + " bytes, over the limit of " +
                                std::to_string(max_bytes));
  }
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<size_t>(size), '\0');
  if (size > 0 && !in.read(bytes.data(), size)) {
    return core::make_error(core::ErrorCode::Io, path, 0, 0, "read failed");
  }
  return bytes;
}

std::string temp_path_beside(const std::string& path) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  return temp_name(target).string();
}

std::optional<std::string> temp_file_target(std::string_view filename) {
  const std::size_t mark = filename.rfind(kTempMark);
  if (mark == std::string_view::npos || mark == 0) return std::nullopt;
  const std::string_view digits = filename.substr(mark + kTempMark.size());
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  const std::string_view name = filename.substr(0, mark);
  if (name.find('/') != std::string_view::npos) return std::nullopt;
  return std::string(name);
}

core::Result<std::string> resolve_output_path(const std::string& path) {
  if (path.empty()) return io_error(path, "empty output path");
  if (fs::path(path).filename().empty()) return io_error(path, "names a folder, not a file");
  std::string current = path;
  // 40 links, as the kernel allows (MAXSYMLINKS).
  for (int hop = 0; hop <= 40; ++hop) {
    struct stat st {};
    if (::lstat(current.c_str(), &st) != 0) {
      const int err = errno;
      if (err == ENOENT) return current;  // nothing there yet: the write creates it
      return io_error(path, "cannot examine " + current + ": " + errno_text(err));
    }
    if (S_ISREG(st.st_mode)) return current;
    if (S_ISLNK(st.st_mode)) {
      std::error_code ec;
      fs::path next = fs::read_symlink(current, ec);
      if (ec) return io_error(path, "cannot read the symbolic link " + current + ": " + ec.message());
      if (next.is_relative()) next = fs::path(current).parent_path() / next;
      current = next.string();
      continue;
    }
    const std::string what = current == path ? "" : "the symbolic link's target " + current + " ";
    return io_error(path, what + "is " + kind_of(st.st_mode) + ", not a regular file: refusing to replace it");
  }
  return io_error(path, "cannot resolve: " + errno_text(ELOOP));
}

core::Status write_file_via_temp(const std::string& path,
                                 const std::function<core::Status(const std::string& temp)>& fill) {
  auto resolved = resolve_output_path(path);
  if (!resolved.ok()) return resolved.error();
  const fs::path target(*resolved);
  if (*resolved == path && target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) return io_error(path, "cannot create folder " + target.parent_path().string() + ": " + ec.message());
  }
  // A regular file being replaced passes its permission bits on.
  struct stat old {};
  const bool replacing = ::stat(target.c_str(), &old) == 0 && S_ISREG(old.st_mode);

  std::string tmp;
  int fd = -1;
  int err = 0;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    tmp = temp_name(target).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    err = errno;
    if (fd < 0 && err != EEXIST) break;
  }
  if (fd < 0) return io_error(path, "cannot create a temporary file beside it: " + errno_text(err));
  ::close(fd);

  core::Status filled = fill(tmp);
  if (!filled.ok()) {
    ::unlink(tmp.c_str());
    return filled;
  }
  if (replacing) ::chmod(tmp.c_str(), old.st_mode & 07777);
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    return io_error(path, "cannot rename the temporary file into place: " + errno_text(err));
  }
  return core::Ok{};
}

core::Status write_file_atomic(const std::string& path, const std::string& bytes) {
  return write_file_via_temp(path, [&](const std::string& tmp) -> core::Status {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) return io_error(path, "cannot open the temporary file: " + errno_text(errno));
    if (const int err = write_fully(fd, bytes); err != 0) {
      ::close(fd);
      return io_error(path, "write failed: " + errno_text(err));
    }
    if (::close(fd) != 0) return io_error(path, "write failed: " + errno_text(errno));
    return core::Ok{};
  });
}

core::Status write_standard_output(const std::string& bytes) {
  std::cout.flush();
  std::fflush(stdout);
  if (const int err = write_fully(STDOUT_FILENO, bytes); err != 0) {
    return io_error("-", "cannot write to standard output: " + errno_text(err));
  }
  return core::Ok{};
}

}  // namespace footfall::io
