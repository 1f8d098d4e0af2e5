// The whole render: files, sizes, frame counts, determinism across runs.
#include "render/movie.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>

#include "render/media/png.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

std::string bytes(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Movie, KeyFramesSpreadEvenlyIncludingFirstAndLast) {
  EXPECT_EQ(key_frame_indices(11, 3), (std::vector<int>{0, 5, 10}));
  EXPECT_EQ(key_frame_indices(2, 4), (std::vector<int>{0, 1}));
  EXPECT_EQ(key_frame_indices(5, 0), (std::vector<int>{}));
  EXPECT_EQ(poster_frame_index(101), 75);
}

TEST(Movie, WritesVideoPosterKeyFramesPlotsAndEveryFrame) {
  const auto dir = testing::scratch("movie_all");
  RenderConfig s = testing::small_settings();
  s.png_frames = true;
  const Animation anim(testing::test_input(1.0), s);
  ASSERT_EQ(anim.frame_count(), 11);  // 0, 0.1, ..., 1.0 s at 10 fps
  int last_done = 0;
  media::Manifest files;
  auto out = render_movie(
      anim, s, dir,
      [&](int done, int total) {
        EXPECT_EQ(total, 11);
        last_done = done;
      },
      &files);
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(last_done, 11);
  const media::RenderSummary& m = out.value();
  EXPECT_EQ(m.frames, 11);
  EXPECT_EQ(files.first(media::FileKind::Video), "video.mp4");
  EXPECT_TRUE(std::filesystem::file_size(dir / "video.mp4") > 0);
  auto poster = media::read_png(dir / files.first(media::FileKind::Poster));
  ASSERT_TRUE(poster.ok());
  EXPECT_EQ(poster.value().width, 320);
  EXPECT_EQ(poster.value().height, 180);
  const auto keys = files.paths(media::FileKind::KeyFrame);
  ASSERT_EQ(keys,
            (std::vector<std::string>{"keyframes/frame_00000.png", "keyframes/frame_00010.png"}));
  ASSERT_EQ(files.paths(media::FileKind::Frame).size(), 11u);
  // Every file the manifest lists exists, and every file in the folder is listed.
  std::set<std::string> listed, found;
  for (const media::OutputFile& f : files.files()) listed.insert(f.path);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      found.insert(std::filesystem::relative(e.path(), dir).generic_string());
  EXPECT_EQ(listed, found);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames/frame_00000.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "frames/frame_00010.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames/frame_00011.png"));
  // The key frame is the same picture as the frame of that index.
  EXPECT_EQ(bytes(dir / "keyframes/frame_00010.png"), bytes(dir / "frames/frame_00010.png"));
  // Every plot as SVG and PNG (3D without simulation: theta, phi, tip error, length, the tip path
  // in x-y and x-z).
  std::vector<std::string> want;
  for (const char* stem : {"theta", "phi", "tip_error", "length", "path_xy", "path_xz"})
    for (const char* ext : {".svg", ".png"}) want.push_back(std::string("plots/") + stem + ext);
  EXPECT_EQ(files.paths(media::FileKind::Plot), want);
  for (const auto& p : files.paths(media::FileKind::Plot))
    EXPECT_TRUE(std::filesystem::file_size(dir / p) > 0) << p;
  auto plot = media::read_png(dir / "plots/theta.png");
  ASSERT_TRUE(plot.ok());
  EXPECT_EQ(plot.value().width, s.plot_width);
  EXPECT_EQ(plot.value().height, s.plot_height);
  // plot_scale: the same plot at twice the pixels.
  RenderConfig s2 = s;
  s2.plot_scale = 2;
  const auto dir2 = testing::scratch("movie_scale2");
  ASSERT_TRUE(render_movie(Animation(testing::test_input(), s2), s2, dir2).ok());
  auto plot2 = media::read_png(dir2 / "plots/theta.png");
  ASSERT_TRUE(plot2.ok());
  EXPECT_EQ(plot2.value().width, 2 * s.plot_width);
  EXPECT_EQ(plot2.value().height, 2 * s.plot_height);
  EXPECT_EQ(bytes(dir / "plots/theta.svg"), bytes(dir2 / "plots/theta.svg"));  // the same figure
}

TEST(Movie, RenderingTheSameSceneTwiceGivesByteIdenticalPngs) {
  RenderConfig s = testing::small_settings();
  s.png_frames = true;
  const Animation anim(testing::test_input(0.5), s);
  const auto a = testing::scratch("movie_det_a"), b = testing::scratch("movie_det_b");
  ASSERT_TRUE(render_movie(anim, s, a).ok());
  ASSERT_TRUE(render_movie(Animation(testing::test_input(0.5), s), s, b).ok());
  for (int i = 0; i < anim.frame_count(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame_%05d.png", i);
    EXPECT_EQ(bytes(a / name), bytes(b / name)) << name;
  }
  EXPECT_EQ(bytes(a / "poster.png"), bytes(b / "poster.png"));
  EXPECT_EQ(bytes(a / "plots/theta.png"), bytes(b / "plots/theta.png"));
}

TEST(Movie, InvalidSettingsAreRejectedBeforeAnyFileIsWritten) {
  const auto dir = testing::scratch("movie_bad");
  RenderConfig s = testing::small_settings();
  s.width = 321;
  const Animation anim(testing::test_input(0.3), testing::small_settings());
  auto out = render_movie(anim, s, dir);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.error().kind, ErrorKind::InvalidInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace softik::render
