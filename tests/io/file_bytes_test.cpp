// io/file_bytes: the one way Footfall writes a file. A write never replaces a symbolic link,
// directory, device or FIFO; a link is written through; errors keep their errno text.
#include "io/file_bytes.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every name in dir that looks like a temporary file.
int temp_files_in(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += temp_file_target(e.path().filename().string()) ? 1 : 0;
  return n;
}

TEST(FileBytes, WritesANewFileAndReplacesARegularOneKeepingItsPermissions) {
  const fs::path dir = test::temp_dir("fb-plain");
  const fs::path p = dir / "sub" / "x.json";  // the folder is created
  ASSERT_TRUE(write_file_atomic(p.string(), "one").ok());
  EXPECT_EQ(read_text(p), "one");
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  ASSERT_TRUE(write_file_atomic(p.string(), "two").ok());
  EXPECT_EQ(read_text(p), "two");
  EXPECT_EQ(fs::status(p).permissions(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(temp_files_in(p.parent_path()), 0);
  fs::remove_all(dir);
}

TEST(FileBytes, WritesThroughASymbolicLinkAndKeepsTheLink) {
  const fs::path dir = test::temp_dir("fb-link");
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "clip.bvh") << "old";
  fs::create_symlink("real/clip.bvh", dir / "link.bvh");  // relative, as `ln -s` makes them
  ASSERT_TRUE(write_file_atomic((dir / "link.bvh").string(), "new").ok());
  EXPECT_TRUE(fs::is_symlink(dir / "link.bvh"));
  EXPECT_EQ(read_text(dir / "real" / "clip.bvh"), "new");
  EXPECT_EQ(temp_files_in(dir), 0);
  EXPECT_EQ(temp_files_in(dir / "real"), 0);
  // A link to a link to a file that does not exist yet: the file is created at the end.
  fs::create_symlink(dir / "real" / "fresh.bvh", dir / "hop2");
  fs::create_symlink("hop2", dir / "hop1");
  ASSERT_TRUE(write_file_atomic((dir / "hop1").string(), "made").ok());
  EXPECT_TRUE(fs::is_symlink(dir / "hop1"));
  EXPECT_TRUE(fs::is_symlink(dir / "hop2"));
  EXPECT_EQ(read_text(dir / "real" / "fresh.bvh"), "made");
  fs::remove_all(dir);
}

TEST(FileBytes, RefusesAFifoAndLeavesItAFifo) {
  const fs::path dir = test::temp_dir("fb-fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const core::Status st = write_file_atomic(fifo.string(), "bytes");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, core::ErrorCode::Io);
  EXPECT_EQ(st.error().file, fifo.string());
  EXPECT_NE(st.error().message.find("FIFO"), std::string::npos) << st.error().message;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(temp_files_in(dir), 0);
  fs::remove_all(dir);
}

// Through a link in a temporary folder, so that code that replaced devices would replace
// only the link, never /dev/null itself.
TEST(FileBytes, RefusesACharacterDeviceBehindALink) {
  const fs::path dir = test::temp_dir("fb-device");
  fs::create_symlink("/dev/null", dir / "null.bvh");
  const core::Status st = write_file_atomic((dir / "null.bvh").string(), "bytes");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("character device"), std::string::npos) << st.error().message;
  EXPECT_TRUE(fs::is_symlink(dir / "null.bvh"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  auto resolved = resolve_output_path("/dev/null");
  EXPECT_FALSE(resolved.ok());
  fs::remove_all(dir);
}

TEST(FileBytes, ADirectoryIsRefusedWithItsReasonNotSuccess) {
  const fs::path dir = test::temp_dir("fb-dir");
  fs::create_directories(dir / "out.bvh");
  const core::Status st = write_file_atomic((dir / "out.bvh").string(), "bytes");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("directory"), std::string::npos) << st.error().message;
  EXPECT_EQ(st.error().message.find("Success"), std::string::npos) << st.error().message;
  EXPECT_TRUE(fs::is_directory(dir / "out.bvh"));
  EXPECT_EQ(temp_files_in(dir), 0);
  fs::remove_all(dir);
}

// The rename itself fails (a folder took the name while the file was written): the error
// says why, in the failing call's own words.
TEST(FileBytes, AFailedRenameKeepsItsErrnoText) {
  const fs::path dir = test::temp_dir("fb-rename");
  const fs::path p = dir / "out.bvh";
  const core::Status st = write_file_via_temp(p.string(), [&](const std::string& tmp) -> core::Status {
    std::ofstream(tmp) << "bytes";
    fs::create_directories(p / "busy");
    return core::Ok{};
  });
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find(std::generic_category().message(EISDIR)), std::string::npos)
      << st.error().message;
  EXPECT_EQ(temp_files_in(dir), 0);
  fs::remove_all(dir);
}

TEST(FileBytes, AFailedFillLeavesTheDestinationAndNoTemporaryFile) {
  const fs::path dir = test::temp_dir("fb-fill");
  const fs::path p = dir / "motion.exr";
  std::ofstream(p) << "previous";
  const core::Status st = write_file_via_temp(p.string(), [&](const std::string& tmp) -> core::Status {
    std::ofstream(tmp) << "half";
    return core::make_error(core::ErrorCode::Io, p.string(), 0, 0, "encoder failed");
  });
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "encoder failed");
  EXPECT_EQ(read_text(p), "previous");
  EXPECT_EQ(temp_files_in(dir), 0);
  fs::remove_all(dir);
}

TEST(FileBytes, ASymbolicLinkLoopIsAnError) {
  const fs::path dir = test::temp_dir("fb-loop");
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("a", dir / "b");
  const core::Status st = write_file_atomic((dir / "a").string(), "bytes");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find(std::generic_category().message(ELOOP)), std::string::npos)
      << st.error().message;
  EXPECT_TRUE(fs::is_symlink(dir / "a"));
  fs::remove_all(dir);
}

TEST(FileBytes, TemporaryNamesAreRecognisedExactly) {
  const fs::path dir = test::temp_dir("fb-names");
  const std::string tmp = fs::path(temp_path_beside((dir / "motion.exr").string())).filename().string();
  EXPECT_EQ(temp_file_target(tmp), "motion.exr");
  EXPECT_EQ(temp_file_target("stats.json.tmp-0"), "stats.json");
  EXPECT_EQ(temp_file_target("a.tmp-123456789"), "a");
  EXPECT_FALSE(temp_file_target("a.tmp-1234567890"));  // more digits than Footfall writes
  EXPECT_FALSE(temp_file_target("a.tmp-"));
  EXPECT_FALSE(temp_file_target("a.tmp-12x"));
  EXPECT_FALSE(temp_file_target(".tmp-12"));
  EXPECT_FALSE(temp_file_target("notes.txt"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
