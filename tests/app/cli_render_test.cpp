// End to end through the built binary: `softik render` writes a browser-playable MP4 (checked
// with ffprobe), PNG frames that are byte-identical across runs, and rejects bad sizes and
// cameras with exit code 2 before any output folder exists.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_support.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

using test::CliRun;
using test::shell;
using test::softik;

fs::path test_dir(const std::string& name) { return test::scratch_dir("app-render", name); }
std::string read(const fs::path& file) { return test::read_file(file); }

TEST(CliRender, BadSizesAndCamerasExitWith2AndCreateNoFolder) {
  const fs::path dir = test_dir("bad");
  for (const std::string args :
       {"--size 321x180", "--size 320x181", "--size 0x0", "--size 100000x100000", "--size big",
        "--camera fisheye", "--fps 0", "--dpi 20", "--dpi 1000"}) {
    const CliRun r = softik("render " + args + " -o out", dir);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("softik: error:"), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
  const CliRun odd = softik("render --size 321x180 -o out", dir);
  EXPECT_NE(odd.err.find("321x180"), std::string::npos) << odd.err;
  EXPECT_NE(odd.err.find("even"), std::string::npos) << odd.err;
}

// --dpi D: plots/*.png at D / 96 times the plot's size in pixels (the PNG header's width and
// height)
TEST(CliRender, DpiScalesThePlotPngs) {
  const fs::path dir = test_dir("dpi");
  const CliRun r = softik("render --size 320x180 --fps 1 --dpi 192 -o out", dir);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  std::ifstream png(dir / "out/plots/theta.png", std::ios::binary);
  unsigned char h[24] = {};
  png.read(reinterpret_cast<char*>(h), 24);
  ASSERT_TRUE(png) << "no PNG header";
  auto be32 = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  EXPECT_EQ(be32(16), 2 * 960);  // [render] plot_width's default, times 192 / 96
  EXPECT_EQ(be32(20), 2 * 360);
}

TEST(CliRender, DefaultSceneGivesPlayableMp4PosterPlotsAndOnePngPerFrame) {
  const fs::path dir = test_dir("default");
  // The built-in scene lasts 10 s: at 2 fps that is frames 0..20.
  const CliRun r = softik("render --size 320x180 --fps 2 --png -o out", dir);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  EXPECT_EQ(r.out, "out\n");  // the folder, for scripts
  for (const char* f : {"video.mp4", "poster.png", "ik.csv", "ik.json", "plots/theta.png",
                        "plots/tip_error.png", "frames/frame_00000.png", "frames/frame_00020.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out/frames/frame_00021.png"));
  EXPECT_NE(r.err.find("21 frames 320x180 @ 2 fps, 4x MSAA"), std::string::npos) << r.err;
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffprobe not installed";
  const CliRun p = shell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames,color_space -of "
      "default=noprint_wrappers=1 out/video.mp4",
      dir);
  ASSERT_EQ(p.code, 0) << p.err;
  for (const char* want : {"codec_name=h264", "pix_fmt=yuv420p", "width=320", "height=180",
                           "nb_read_frames=21", "color_space=bt709"})
    EXPECT_NE(p.out.find(want), std::string::npos) << want << "\n" << p.out;
}

TEST(CliRender, SameSceneTwiceGivesByteIdenticalPngs) {
  const fs::path dir = test_dir("twice");
  const std::string args = "render --size 160x90 --fps 1 --png --camera top -o ";
  ASSERT_LE(softik(args + "a", dir).code, 1);
  ASSERT_LE(softik(args + "b", dir).code, 1);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "a/frames")) {
    const fs::path other = dir / "b/frames" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(read(e.path()), read(other)) << e.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 11);
  EXPECT_EQ(read(dir / "a/poster.png"), read(dir / "b/poster.png"));
}

}  // namespace
}  // namespace softik::app

namespace softik::app {
namespace {

// Without a usable GL 3.3 context (Mesa told to offer only 2.1) the render stops with exit code 3
// and a message naming OSMesa, and no output folder appears (never a black video).
TEST(CliRender, NoGlContextIsExitThreeWithoutAnOutputFolder) {
  const fs::path dir = test::scratch_dir("app-render", "no-gl");
  const test::CliRun r = test::shell("MESA_GL_VERSION_OVERRIDE=2.1 '" + std::string(SOFTIK_BINARY) +
                                         "' render --size 160x90 --fps 1 -o out",
                                     dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("OpenGL 3.3 core context with OSMesa"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace softik::app
