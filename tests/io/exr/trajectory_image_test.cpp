#include "io/exr/trajectory_image.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <thread>

#include "core/rotation.h"
#include "io/exr/trajectory_panels.h"
#include "io/file_bytes.h"
#include "tests/io/exr/exr_test_support.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

// A synthetic walk along heading_rad (in the x-z plane), 120 fps: alternating stance and
// swing per foot, source already scaled, retargeted equal to it except for a dip of the
// left heel into the floor (frames 200..229), which is flagged distorted.
TrajectoryInput synthetic_walk(int frames, double heading_rad) {
  TrajectoryInput in;
  const Eigen::Vector3d forward(std::cos(heading_rad), 0.0, -std::sin(heading_rad));
  const Eigen::Vector3d left = Eigen::Vector3d::UnitY().cross(forward);
  const double speed_m_s = 0.8, period_s = 1.1, fps = 120.0;
  const double step_m = speed_m_s * period_s;  // each foot advances this much per cycle
  for (int s = 0; s < 2; ++s) in.contact[s].resize(static_cast<size_t>(frames));
  in.distorted.resize(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    in.root_m.push_back(forward * (speed_m_s * t) + Eigen::Vector3d(0, 0.55 + 0.01 * std::sin(4 * core::kPi * t / period_s), 0));
    for (int s = 0; s < 2; ++s) {
      const double phase = std::fmod(t / period_s + 0.5 * s, 1.0);  // 0..0.6 stance, 0.6..1 swing
      const double cycle = std::floor(t / period_s + 0.5 * s);
      double along = 0.0, lift = 0.0;
      if (phase < 0.6) {
        along = cycle * step_m;
        in.contact[s][static_cast<size_t>(f)] = true;
      } else {
        const double u = (phase - 0.6) / 0.4;
        along = cycle * step_m + step_m * (0.5 - 0.5 * std::cos(core::kPi * u));
        lift = 0.08 * std::sin(core::kPi * u);
      }
      const double side = s == 0 ? 0.09 : -0.09;
      const Eigen::Vector3d heel = forward * (along - 0.5 * s * step_m) + left * side +
                                   Eigen::Vector3d(0, 0.08 + lift, 0);
      const Eigen::Vector3d toe = heel + forward * 0.14 + Eigen::Vector3d(0, -0.06 + 0.4 * lift, 0);
      in.source[s].heel_m.push_back(heel);
      in.source[s].toe_m.push_back(toe);
      Eigen::Vector3d rheel = heel, rtoe = toe;
      // The left foot's second stance (frames 132..211): it sinks into the floor and slides.
      if (s == 0 && f >= 140 && f < 200) {
        const double u = (f - 140) / 60.0;
        const double dip = 0.1 * std::sin(core::kPi * u);
        rheel.y() -= dip;
        rtoe.y() -= dip;
        rheel += forward * (0.05 * u);
        rtoe += forward * (0.05 * u);
        in.distorted[static_cast<size_t>(f)] = rheel.y() < 0.0;
      }
      in.retargeted[s].heel_m.push_back(rheel);
      in.retargeted[s].toe_m.push_back(rtoe);
    }
  }
  in.title = "SYNTHETIC WALK - SCALE 0.6";
  in.frame_time_s = 1.0 / fps;
  return in;
}

Eigen::Vector3f pixel(const RgbImage& img, int x, int y) {
  const float* p = &img.rgb[(static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)) * 3];
  return {p[0], p[1], p[2]};
}

// Hue classes of linear pixels, loose enough for antialiased and blended edges.
bool is_blue(const Eigen::Vector3f& p) { return p.z() > 0.12f && p.z() > 2.0f * p.x(); }
bool is_orange(const Eigen::Vector3f& p) {
  return p.x() > 0.6f && p.y() > 0.2f * p.x() && p.y() < 0.6f * p.x() && p.z() < 0.3f * p.x();
}
bool is_green(const Eigen::Vector3f& p) { return p.y() > 0.4f && p.y() > 2.0f * p.x() && p.y() > 2.0f * p.z(); }
bool is_red(const Eigen::Vector3f& p) { return p.x() > 0.5f && p.y() < 0.1f * p.x() && p.z() < 0.1f * p.x(); }

TEST(TrajectoryImage, MainTravelDirectionIsThePrincipalAxisSignedAlongTheMotion) {
  for (double heading_deg : {0.0, 30.0, 135.0, -100.0}) {
    const double a = core::deg_to_rad(heading_deg);
    std::vector<Eigen::Vector3d> root;
    for (int f = 0; f < 300; ++f) {
      // Forward motion with side-to-side sway.
      const double d = 0.01 * f;
      const double sway = 0.05 * std::sin(0.2 * f);
      root.emplace_back(d * std::cos(a) - sway * std::sin(a), 1.0, d * std::sin(a) + sway * std::cos(a));
    }
    const Eigen::Vector2d dir = main_travel_direction(root);
    EXPECT_NEAR(dir.x(), std::cos(a), 0.01) << heading_deg;
    EXPECT_NEAR(dir.y(), std::sin(a), 0.01) << heading_deg;
  }
  // Standing still: +x.
  std::vector<Eigen::Vector3d> still(50, Eigen::Vector3d(3, 1, 4));
  EXPECT_EQ(main_travel_direction(still), Eigen::Vector2d(1, 0));
  EXPECT_EQ(main_travel_direction({}), Eigen::Vector2d(1, 0));
}

using trajectory_detail::Rect;
using trajectory_detail::TrajectoryLayout;

// Counts the pixels of rect that pass pred.
template <typename Pred>
int count_in(const RgbImage& img, const Rect& r, Pred pred) {
  int n = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) n += pred(pixel(img, x, y));
  }
  return n;
}

// Every drawing area: the two height plots, the three strips, the top view.
std::vector<Rect> drawing_areas(const TrajectoryLayout& l) {
  return {l.height_plot[0], l.height_plot[1], l.contact_strip[0], l.contact_strip[1], l.distorted_strip, l.top_plot};
}

TEST(TrajectoryImage, DrawsBothCurvesContactsAndDistortionsOnADarkBackground) {
  const TrajectoryInput in = synthetic_walk(480, core::deg_to_rad(30.0));
  auto img = render_trajectory_image(in);
  ASSERT_TRUE(img.ok()) << core::format_error(img.error());
  ASSERT_EQ(img->width, 640);
  ASSERT_EQ(img->height, 400);
  const TrajectoryLayout layout = trajectory_detail::trajectory_layout(in, {});
  // Corner: dark background.
  EXPECT_LT(pixel(*img, 2, 2).maxCoeff(), 0.02f);
  // Each curve colour in each height plot and in the top view.
  for (const Rect& r : {layout.height_plot[0], layout.top_plot}) {
    EXPECT_GT(count_in(*img, r, is_blue), 300);
    EXPECT_GT(count_in(*img, r, is_orange), 300);
  }
  EXPECT_GT(count_in(*img, layout.contact_strip[0], is_green), 500);
  EXPECT_GT(count_in(*img, layout.contact_strip[1], is_green), 500);
  EXPECT_GT(count_in(*img, layout.top_plot, is_green), 20) << "stance dots";
  EXPECT_GT(count_in(*img, layout.distorted_strip, is_red), 20);
  EXPECT_GT(count_in(*img, layout.top_plot, is_red), 20) << "the distorted part of the path";
  // Without contacts and distortions, no green or red is drawn in any drawing area.
  TrajectoryInput plain = in;
  plain.contact = {};
  plain.distorted = {};
  auto img2 = render_trajectory_image(plain);
  ASSERT_TRUE(img2.ok());
  for (const Rect& r : drawing_areas(layout)) {
    EXPECT_EQ(count_in(*img2, r, is_green), 0);
    EXPECT_EQ(count_in(*img2, r, is_red), 0);
  }
}

// The ground colour (sRGB 0.66, 0.58, 0.40, linearised).
bool is_ground(const Eigen::Vector3f& p) { return p.x() > 0.3f && p.x() < 0.45f && p.z() > 0.1f && p.z() < 0.18f; }

// The row of rect with the most pixels passing pred in columns [x0, x1).
template <typename Pred>
int best_row(const RgbImage& img, const Rect& r, int x0, int x1, Pred pred, int* count = nullptr) {
  int best = -1, best_count = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    int c = 0;
    for (int x = x0; x < x1; ++x) c += pred(pixel(img, x, y));
    if (c > best_count) {
      best_count = c;
      best = y;
    }
  }
  if (count) *count = best_count;
  return best;
}

// Both feet standing still with the heel at 0.30 m and the toe at 0.10 m above a ground at
// world y = 0.5 (world y 0.8 and 0.6).
TrajectoryInput standing(int frames) {
  TrajectoryInput in;
  for (int f = 0; f < frames; ++f) {
    in.root_m.emplace_back(0.001 * f, 1.4, 0.0);
    for (int s = 0; s < 2; ++s) {
      const double side = s == 0 ? 0.1 : -0.1;
      for (auto* t : {&in.source[s], &in.retargeted[s]}) {
        t->heel_m.emplace_back(0.001 * f, 0.8, side);
        t->toe_m.emplace_back(0.001 * f + 0.15, 0.6, side);
      }
    }
  }
  in.ground_y_m = 0.5;
  in.frame_time_s = 1.0 / 120.0;
  return in;
}

TEST(TrajectoryImage, HeightsAboveTheGroundLandOnTheirRows) {
  const TrajectoryInput in = standing(600);
  auto img = render_trajectory_image(in);
  ASSERT_TRUE(img.ok()) << core::format_error(img.error());
  const TrajectoryLayout layout = trajectory_detail::trajectory_layout(in, {});
  for (int foot = 0; foot < 2; ++foot) {
    const Rect& r = layout.height_plot[foot];
    // Columns away from the grid lines' labels: the middle half.
    const int x0 = r.x0 + r.width() / 4, x1 = r.x1 - r.width() / 4;
    int ground_count = 0;
    const int ground = best_row(*img, r, x0, x1, is_ground, &ground_count);
    ASSERT_GT(ground_count, r.width() / 3) << "no ground line in plot " << foot;
    EXPECT_NEAR(ground, layout.row_of_height(foot, 0.0), 1.0);
    // The result's heel line (orange on the left, yellow on the right: both red-dominant)
    // is brightest on the row of 0.30 m, the toe's on the row of 0.10 m.
    auto result_colour = [](const Eigen::Vector3f& p) { return p.x() > 0.6f && p.z() < 0.3f * p.x(); };
    const int heel = best_row(*img, r, x0, x1, result_colour);
    EXPECT_NEAR(heel + 0.5, layout.row_of_height(foot, 0.30), 1.0);
    // Independently of the layout's numbers: the heel is 3x as far above the ground as the
    // toe, in rows too.
    // The toe's line is thinner and lighter: red-dominant, between the heel and the ground.
    Rect below_heel = r;
    below_heel.y0 = heel + 3;
    below_heel.y1 = ground - 3;
    const int toe = best_row(*img, below_heel, x0, x1,
                             [](const Eigen::Vector3f& p) { return p.x() > 0.15f && p.x() > 1.5f * p.z(); });
    EXPECT_NEAR(toe + 0.5, layout.row_of_height(foot, 0.10), 1.0);
    EXPECT_NEAR((ground - heel) / static_cast<double>(ground - toe), 3.0, 0.15) << heel << " " << toe << " " << ground;
  }
}

// The columns of strip r whose middle pixel passes pred.
template <typename Pred>
std::vector<bool> columns_where(const RgbImage& img, const Rect& r, Pred pred) {
  std::vector<bool> out;
  for (int x = r.x0; x < r.x1; ++x) out.push_back(pred(pixel(img, x, (r.y0 + r.y1) / 2)));
  return out;
}

TEST(TrajectoryImage, ContactStripIsGreenOverThePlantedHalfOnly) {
  // Longer and shorter than the plot is wide: many frames per column, and many columns per frame.
  for (int frames : {4500, 301}) {
    TrajectoryInput in = standing(frames);
    in.contact[0].assign(static_cast<size_t>(frames), false);
    for (int f = 0; f < frames / 2; ++f) in.contact[0][static_cast<size_t>(f)] = true;
    auto img = render_trajectory_image(in);
    ASSERT_TRUE(img.ok());
    const TrajectoryLayout layout = trajectory_detail::trajectory_layout(in, {});
    const std::vector<bool> green = columns_where(*img, layout.contact_strip[0], is_green);
    const int cols = static_cast<int>(green.size());
    // Frame frames / 2 starts at column (frames / 2) * cols / frames.
    const double edge = (frames / 2) * static_cast<double>(cols) / frames;
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < edge) {
        EXPECT_TRUE(green[static_cast<size_t>(c)]) << frames << " frames, column " << c;
      }
      if (c > edge + 1) {
        EXPECT_FALSE(green[static_cast<size_t>(c)]) << frames << " frames, column " << c;
      }
    }
    // The right foot has no contacts: no green in its strip.
    EXPECT_EQ(count_in(*img, layout.contact_strip[1], is_green), 0);
  }
}

TEST(TrajectoryImage, DistortedStripIsRedOverTheDistortedFramesColumnsOnly) {
  for (int frames : {4500, 301}) {
    TrajectoryInput in = standing(frames);
    in.distorted.assign(static_cast<size_t>(frames), false);
    const int a = frames * 3 / 10, b = frames * 4 / 10;  // distorted frames [a, b)
    for (int f = a; f < b; ++f) in.distorted[static_cast<size_t>(f)] = true;
    in.distorted[static_cast<size_t>(frames - 1)] = true;  // a single frame is visible too
    auto img = render_trajectory_image(in);
    ASSERT_TRUE(img.ok());
    const TrajectoryLayout layout = trajectory_detail::trajectory_layout(in, {});
    const std::vector<bool> red = columns_where(*img, layout.distorted_strip, is_red);
    const int cols = static_cast<int>(red.size());
    const double ca = a * static_cast<double>(cols) / frames, cb = b * static_cast<double>(cols) / frames;
    for (int c = 0; c < cols; ++c) {
      const bool inside = c >= ca && c + 1 <= cb;
      const bool outside = c + 1 < ca || (c > cb && c + 1 < cols - std::max(1.0, cols / static_cast<double>(frames)));
      if (inside) {
        EXPECT_TRUE(red[static_cast<size_t>(c)]) << frames << " frames, column " << c;
      }
      if (outside) {
        EXPECT_FALSE(red[static_cast<size_t>(c)]) << frames << " frames, column " << c;
      }
    }
    EXPECT_TRUE(red.back()) << frames << " frames: the last frame's column";
  }
}

TEST(TrajectoryImage, RejectsMismatchedArraysAndNonFinitePoints) {
  TrajectoryInput in = synthetic_walk(100, 0.0);
  TrajectoryInput a = in;
  a.source[1].heel_m.pop_back();
  EXPECT_EQ(render_trajectory_image(a).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryInput b = in;
  b.retargeted[0].toe_m[5].x() = std::nan("");
  EXPECT_EQ(render_trajectory_image(b).error().code, core::ErrorCode::NonFinite);
  TrajectoryInput c = in;
  c.distorted.resize(3);
  EXPECT_EQ(render_trajectory_image(c).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryImageOptions small;
  small.width = 100;
  EXPECT_EQ(render_trajectory_image(in, small).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryImageOptions low;
  low.height = 199;
  EXPECT_EQ(render_trajectory_image(in, low).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryImageOptions smallest;
  smallest.width = 256;
  smallest.height = 200;
  auto tiny = render_trajectory_image(in, smallest);
  ASSERT_TRUE(tiny.ok());
  EXPECT_EQ(tiny->rgb.size(), 256u * 200u * 3u);
  TrajectoryInput e = in;
  e.frame_time_s = -0.01;
  EXPECT_EQ(render_trajectory_image(e).error().code, core::ErrorCode::InvalidArgument);
  e.frame_time_s = std::nan("");
  EXPECT_EQ(encode_trajectory_image(e).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryInput g = in;
  g.ground_y_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(render_trajectory_image(g).error().code, core::ErrorCode::InvalidArgument);
  TrajectoryInput unknown_rate = in;
  unknown_rate.frame_time_s = 0.0;  // allowed: the axis counts frames
  EXPECT_TRUE(render_trajectory_image(unknown_rate).ok());
  TrajectoryInput d = in;
  d.source[0].toe_m.clear();  // no toe: allowed
  EXPECT_TRUE(render_trajectory_image(d).ok());
  TrajectoryInput one;
  one.root_m = {Eigen::Vector3d(0, 1, 0)};
  for (int s = 0; s < 2; ++s) {
    one.source[s].heel_m = {Eigen::Vector3d(0.1 * s, 0.05, 0)};
    one.retargeted[s].heel_m = {Eigen::Vector3d(0.1 * s, 0.05, 0)};
  }
  EXPECT_TRUE(render_trajectory_image(one).ok()) << "a single frame still draws";
}

TEST(TrajectoryImage, WritesAnExrThatOiiotoolConvertsToPng) {
  const TrajectoryInput in = synthetic_walk(480, core::deg_to_rad(30.0));
  const fs::path dir = test::temp_dir("trajectory");
  const std::string exr = (dir / "walk.exr").string();
  auto st = write_trajectory_image(exr, in);
  ASSERT_TRUE(st.ok()) << core::format_error(st.error());
  auto bytes = read_file_bytes(exr);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(bytes->substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
  if (const char* keep = std::getenv("FOOTFALL_KEEP_TRAJECTORY_EXR")) fs::copy_file(exr, keep, fs::copy_options::overwrite_existing);
  if (!test::executable_exists("/usr/bin/oiiotool")) GTEST_SKIP() << "oiiotool is absent (openimageio-tools)";
  const std::string png = (dir / "walk.png").string();
  int status = 0;
  const std::string out =
      test::run_command("/usr/bin/oiiotool '" + exr + "' --ch R,G,B --colorconvert linear sRGB -o '" + png +
                        "' 2>&1", &status);
  ASSERT_EQ(status, 0) << out;
  auto png_bytes = read_file_bytes(png);
  ASSERT_TRUE(png_bytes.ok());
  EXPECT_EQ(png_bytes->substr(1, 3), "PNG");
  // oiiotool reports the size and channels of what it wrote.
  const std::string info = test::run_command("/usr/bin/oiiotool --info '" + png + "' 2>&1", &status);
  EXPECT_NE(info.find("640 x  400, 3 channel"), std::string::npos) << info;
  // The PNG is sRGB-encoded: its background is the designed sRGB value (0.07 = 18/255),
  // not the linear value stored in the EXR (0.006 = 2/255).
  const std::string corner = test::run_command(
      "/usr/bin/oiiotool '" + png + "' --cut 1x1+2+2 --printstats 2>&1 | grep -i 'stats Avg'", &status);
  EXPECT_NE(corner.find("Stats Avg: 0.0705"), std::string::npos) << corner;
  fs::remove_all(dir);
}

// The in-memory encoding is the file write_trajectory_image writes, byte for byte, and
// OpenImageIO (not our code) reads it: size, type, attributes, and the strips' colours where
// the input puts them.
TEST(TrajectoryImage, EncodedBytesAreTheWrittenFileAndOpenImageIoReadsTheStrips) {
  TrajectoryInput in = standing(900);
  in.title = "STANDING";
  in.contact[1].assign(900, false);
  for (int f = 450; f < 900; ++f) in.contact[1][static_cast<size_t>(f)] = true;  // right foot: second half
  auto bytes = encode_trajectory_image(in);
  ASSERT_TRUE(bytes.ok()) << core::format_error(bytes.error());
  const fs::path dir = test::temp_dir("trajectory-encode");
  const std::string path = (dir / "standing.exr").string();
  ASSERT_TRUE(write_trajectory_image(path, in).ok());
  auto file = read_file_bytes(path);
  ASSERT_TRUE(file.ok());
  EXPECT_TRUE(file.value() == bytes.value()) << "encode and write differ";
  TrajectoryImageOptions memory;
  memory.write_via = ExrWriteVia::Memory;
  ASSERT_TRUE(write_trajectory_image(path, in, memory).ok());
  EXPECT_TRUE(read_file_bytes(path).value() == bytes.value()) << "the memory write path differs";
  if (!test::executable_exists("/usr/bin/oiiotool")) GTEST_SKIP() << "oiiotool is absent (openimageio-tools)";
  int status = 0;
  const std::string info = test::run_command("/usr/bin/oiiotool --info -v '" + path + "' 2>&1", &status);
  ASSERT_EQ(status, 0) << info;
  EXPECT_NE(info.find("640 x  400, 3 channel, half openexr"), std::string::npos) << info;
  EXPECT_NE(info.find("footfall:kind: \"trajectoryImage\""), std::string::npos) << info;
  EXPECT_NE(info.find("footfall:title: \"STANDING\""), std::string::npos) << info;
  const TrajectoryLayout layout = trajectory_detail::trajectory_layout(in, {});
  // Mean linear RGB of one pixel, as OpenImageIO reads it.
  auto read_pixel = [&](int x, int y) {
    const std::string out = test::run_command("/usr/bin/oiiotool '" + path + "' --cut 1x1+" + std::to_string(x) + "+" +
                                                  std::to_string(y) + " --printstats 2>&1 | grep -i 'stats Avg'",
                                              &status);
    Eigen::Vector3f p(-1, -1, -1);
    const size_t colon = out.find(':');
    if (colon != std::string::npos) {
      std::istringstream ls(out.substr(colon + 1));
      ls >> p.x() >> p.y() >> p.z();
    }
    return p;
  };
  const Rect& left = layout.contact_strip[0];
  const Rect& right = layout.contact_strip[1];
  const int mid_y = (right.y0 + right.y1) / 2;
  const int quarter = right.x0 + right.width() / 4, three_quarters = right.x0 + 3 * right.width() / 4;
  EXPECT_FALSE(is_green(read_pixel(quarter, mid_y))) << read_pixel(quarter, mid_y).transpose();
  EXPECT_TRUE(is_green(read_pixel(three_quarters, mid_y))) << read_pixel(three_quarters, mid_y).transpose();
  EXPECT_FALSE(is_green(read_pixel(three_quarters, (left.y0 + left.y1) / 2)));
  // The green is the palette's: sRGB (0.35, 0.95, 0.45), drawn as the 8-bit codes (89, 242,
  // 115) and linearised, to half precision.
  const Eigen::Vector3f g = read_pixel(three_quarters, mid_y);
  EXPECT_NEAR(g.x(), 0.09990f, 1e-4f);
  EXPECT_NEAR(g.y(), 0.88792f, 5e-4f);
  EXPECT_NEAR(g.z(), 0.17144f, 1e-4f);
  fs::remove_all(dir);
}

// A thread keeps its canvas between images, and the canvas clears its per-pixel stroke
// coverage only when the size changes (every stroke leaves it zero): so an image must come
// out byte for byte the same whatever the thread drew before it, at the same or another size.
TEST(TrajectoryImage, BytesDoNotDependOnTheImagesDrawnBefore) {
  const TrajectoryInput walk = synthetic_walk(480, core::deg_to_rad(30.0));
  TrajectoryInput still = standing(300);
  still.title = "STANDING";
  std::string first_thread;  // the first image of a thread
  std::thread([&] { first_thread = encode_trajectory_image(walk).value(); }).join();
  auto first = encode_trajectory_image(walk);
  ASSERT_TRUE(first.ok()) << core::format_error(first.error());
  TrajectoryImageOptions other_size;
  other_size.width = 300;
  other_size.height = 220;
  for (const TrajectoryImageOptions& between : {TrajectoryImageOptions{}, other_size}) {
    ASSERT_TRUE(encode_trajectory_image(still, between).ok());
    auto again = encode_trajectory_image(walk);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again.value() == first.value()) << "after an image of " << between.width << " x " << between.height;
  }
  EXPECT_TRUE(first_thread == first.value()) << "the first image of a thread differs";
}

}  // namespace
}  // namespace footfall::io
