// Shared helpers for the test binaries: Eigen near-equality, data locations and shell
// commands (for the third-party tools that check outputs).
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace footfall::test {

inline ::testing::AssertionResult vectors_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                               double tol) {
  const double d = (a - b).norm();
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "|(" << a.transpose() << ") - (" << b.transpose()
                                       << ")| = " << d << " > " << tol;
}

// Rotations equal up to sign, within tol radians.
inline ::testing::AssertionResult rotations_near(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                                 double tol_rad) {
  // atan2 form: accurate for tiny angles, where acos of the dot product is not.
  const Eigen::Quaterniond r = a.normalized().conjugate() * b.normalized();
  const double d = 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
  if (d <= tol_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rotations differ by " << d << " rad > " << tol_rad;
}

// The project's source folder (for data/ samples and tests/data fixtures).
inline std::filesystem::path source_dir() { return FOOTFALL_SOURCE_DIR; }
// ../shared/data, or empty if absent (tests then GTEST_SKIP).
inline std::filesystem::path shared_data() {
  if (const char* env = std::getenv("FOOTFALL_SHARED_DATA")) return env;
  std::filesystem::path p = FOOTFALL_SHARED_DATA;
  std::error_code ec;
  return std::filesystem::is_directory(p, ec) ? p : std::filesystem::path();
}

#define FOOTFALL_REQUIRE_SHARED_DATA()                                              \
  do {                                                                              \
    if (::footfall::test::shared_data().empty())                                     \
      GTEST_SKIP() << "../shared/data is absent; set FOOTFALL_SHARED_DATA to run";   \
  } while (0)

// A fresh temporary folder per call.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto base = std::filesystem::temp_directory_path() /
              ("footfall-test-" + name + "-" + std::to_string(::getpid()) + "-" +
               std::to_string(std::rand()));
  std::filesystem::create_directories(base);
  return base;
}

// Standard output of a shell command ("" when it cannot start). *exit_code (optional): its
// exit status, or -1 when it could not start or did not exit normally.
inline std::string run_command(const std::string& command, int* exit_code = nullptr) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    if (exit_code) *exit_code = -1;
    return out;
  }
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (exit_code) *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// The footfall executable ctest names in FOOTFALL_EXE, or "" (tests then GTEST_SKIP).
inline std::string footfall_exe() {
  const char* exe = std::getenv("FOOTFALL_EXE");
  return exe ? exe : "";
}

#define FOOTFALL_REQUIRE_EXE()                                                   \
  do {                                                                           \
    if (::footfall::test::footfall_exe().empty())                                \
      GTEST_SKIP() << "FOOTFALL_EXE is not set (run via ctest)";                 \
  } while (0)

// A whole file's bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace footfall::test
