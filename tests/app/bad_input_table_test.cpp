// Bad input, faults and oversized work, one row per class (issue 15): each row sets up files in a
// fresh folder, runs one softik command there and states the exit code and the message fragments
// stderr must hold. Every row also checks what must never happen: a crash or hang (exit >= 124),
// raw terminal control bytes or a 300-digit number in stderr, and, for exit 2, any file written
// or removed (the folder is snapshotted before and after).
//
// `before` records how softik behaved on bfece07 (the issue's baseline): "holds" or what went
// wrong. To see the baseline fail its rows, point the table at an old binary:
//   SOFTIK_BAD_INPUT_BINARY=/path/to/old/softik build/release/tests/softik_app_tests
//     --gtest_filter='*BadInputTable*'   (one command line)
// The issue names 26 failing classes and says 48 held without listing them; the table holds the
// named ones plus the classes of the same categories we could think of (see `before`).
//
// Sections: [helpers] [scenes] [rows] [runner]
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "render/gl_context.hpp"
#include "render/media/png.hpp"

namespace softik::test {
namespace {

// [helpers] ------------------------------------------------------------------------------------

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::string small_png(int w, int h, std::uint8_t grey) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4, grey);
  for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
  const std::vector<std::uint8_t> bytes = media::encode_png(rgba.data(), w, h);
  return std::string(bytes.begin(), bytes.end());
}

void put_be32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}

void put_chunk(std::string& png, const char* type, const std::string& data) {
  put_be32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put_be32(png, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                                                 static_cast<uInt>(body.size()))));
}

// A valid 8-bit greyscale PNG of w x h black pixels, deflated in a stream (a 20000 x 20000 one is
// ~400 KB on disk and 1.6 GB as RGBA once decoded).
std::string big_grey_png(std::uint32_t w, std::uint32_t h) {
  std::string png("\x89PNG\r\n\x1a\n", 8), ihdr;
  put_be32(ihdr, w);
  put_be32(ihdr, h);
  ihdr +=
      std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit, greyscale, deflate, no filter, no interlace
  put_chunk(png, "IHDR", ihdr);
  z_stream z{};
  deflateInit(&z, 9);
  std::string row(w + 1, '\0'), idat;
  std::vector<unsigned char> out(1 << 16);
  for (std::uint32_t y = 0; y <= h; ++y) {
    z.next_in = reinterpret_cast<Bytef*>(row.data());
    z.avail_in = y < h ? static_cast<uInt>(row.size()) : 0;
    const int flush = y < h ? Z_NO_FLUSH : Z_FINISH;
    do {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      deflate(&z, flush);
      idat.append(reinterpret_cast<char*>(out.data()), out.size() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  put_chunk(png, "IDAT", idat);
  put_chunk(png, "IEND", "");
  return png;
}

// Every path below `dir` with its size (files) or "/" (folders): what a bad input must not change.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it =
           fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::file_status st = it->symlink_status(ec);
    const std::string rel = fs::relative(it->path(), dir, ec).string();
    if (fs::is_regular_file(st))
      out[rel] = std::to_string(fs::file_size(it->path(), ec));
    else
      out[rel] = fs::is_directory(st) ? "/" : "special";
    if (fs::is_symlink(st)) it.disable_recursion_pending();
  }
  return out;
}

// [scenes] -------------------------------------------------------------------------------------

// The issue's `B`: a one-segment flower of 50 points over 2 s. Line numbers are used below.
const std::string kB =
    "name = \"b\"\n"        // 1
    "[robot]\n"             // 2
    "[[robot.segments]]\n"  // 3
    "length_mm = 64.4\n"    // 4
    "[trajectory]\n"        // 5
    "kind = \"flower\"\n"   // 6
    "points = 50\n"         // 7
    "duration_s = 2.0\n";   // 8

std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "scene has no \"" << from << "\"";
  else
    text.replace(at, from.size(), to);
  return text;
}

const std::string kRobot =
    "name = \"b\"\n[robot]\n[[robot.segments]]\nlength_mm = 64.4\n";  // 4 lines

// Line 5.. of an expression scene: x on line 9 (value at column 5).
std::string expression_scene(const std::string& x) {
  return kRobot + "[trajectory]\nkind = \"expression\"\npoints = 50\nt = [0.0, 6.0]\nx = \"" + x +
         "\"\ny = \"0\"\nz = \"60\"\n";
}

// A waypoint scene reading `file` (line 7, value at column 8).
std::string waypoint_scene(const std::string& file) {
  return kRobot + "[trajectory]\nkind = \"waypoints\"\nfile = \"" + file + "\"\n";
}

const std::string kCsv = "x,y,z\n10,0,60\n12,2,60\n14,0,61\n";
const std::string kStagingMarkerOf999999 = "softik staging folder of process 999999\n";

// [rows] ---------------------------------------------------------------------------------------

struct Row {
  std::string id;
  std::map<std::string, std::string> files;  // written before the command (relative paths)
  std::string setup;                         // shell commands run first in the folder
  std::string command;                       // softik arguments
  int code;                                  // expected exit code
  std::vector<std::string> fragments;        // each must appear in stderr
  std::string before;                        // bfece07: "holds" or what happened
  std::vector<std::string> must_exist = {};  // data that must survive (exit 0/1 rows)
  std::vector<std::string> must_vanish = {};
  std::function<void(const fs::path&)> make = {};  // writes large files (only when the row runs)
};

std::vector<Row> rows() {
  const std::string B = kB;
  const std::string png = small_png(8, 8, 128);
  std::vector<Row> r;
  // One row per line, a table to read across (clang-format would put every field on its own line).
  // clang-format off
  // -- Scene file: what the path is -----------------------------------------------------------
  r.push_back({"scene-missing", {}, "", "check nope.toml", 2, {"nope.toml: scene file not found"}, "holds"});
  r.push_back({"scene-folder", {}, "mkdir d.toml", "check d.toml", 2, {"d.toml: is a folder"}, "holds"});
  r.push_back({"scene-dev-zero", {}, "", "check /dev/zero", 2, {"/dev/zero: is a character device"},
               "grew past 2 GB (issue item 6)"});
  r.push_back({"scene-fifo", {}, "mkfifo f.toml", "check f.toml", 2, {"f.toml: is a FIFO"},
               "blocked forever (item 6)"});
  r.push_back({"scene-over-1-mib", {}, "", "check big.toml", 2, {"big.toml: is 1048", "over the 1 MiB limit of a scene file"},
               "read it all (no limit)", {}, {},
               [B](const fs::path& dir) { std::ofstream(dir / "big.toml") << B << "# " << std::string(1 << 20, 'x') << "\n"; }});
  r.push_back({"scene-empty", {{"e.toml", ""}}, "", "check e.toml", 2, {"e.toml", "name: is missing"}, "holds"});
  r.push_back({"scene-binary", {{"p.toml", png}}, "", "check p.toml", 2, {"p.toml:1:", "invalid TOML"}, "holds"});
  r.push_back({"scene-bom", {{"bom.toml", "\xEF\xBB\xBF" + B}}, "", "check bom.toml", 0, {}, "holds"});
  r.push_back({"scene-invalid-utf8", {{"u.toml", with(B, "\"b\"", "\"b\xFF\"")}}, "", "check u.toml", 2,
               {"u.toml:1:", "invalid TOML"}, "holds"});
  // -- TOML structure ---------------------------------------------------------------------------
  r.push_back({"toml-syntax", {{"s.toml", "name = \"b\"\n[robot\n"}}, "", "check s.toml", 2, {"s.toml:2:", "invalid TOML"}, "holds"});
  r.push_back({"toml-deep-header", {{"h.toml", "name = \"b\"\n[" + repeat("a.", 49999) + "a]\n"}}, "", "check h.toml", 2,
               {"h.toml:2:", "more than 32 dotted parts"}, "segfault in toml++ (exit 139, item 2)"});
  r.push_back({"toml-deep-dotted-key", {{"k.toml", "name = \"b\"\n" + repeat("a.", 49999) + "a = 1\n"}}, "", "check k.toml", 2,
               {"k.toml:2:", "more than 32 dotted parts"}, "segfault in toml++ (exit 139, item 2)"});
  r.push_back({"toml-deep-array", {{"a.toml", B + "x = " + repeat("[", 300) + repeat("]", 300) + "\n"}}, "", "check a.toml", 2,
               {"a.toml:9:", "nested more than 32 deep"}, "holds (exit 2, toml++'s own nesting limit of 256; the row checks the new message)"});
  r.push_back({"toml-deep-inline-table", {{"i.toml", B + "x = " + repeat("{a = ", 200) + "1" + repeat("}", 200) + "\n"}}, "",
               "check i.toml", 2, {"i.toml:9:", "nested more than 32 deep"}, "holds (exit 2, toml++'s own nesting limit; the row checks the new message)"});
  r.push_back({"toml-long-key", {{"l.toml", B + repeat("k", 5000) + " = 1\n"}}, "", "check l.toml", 2,
               {"l.toml:9:", "a key longer than 1024 characters"}, "holds (exit 2, \"unknown key\"; the row checks the new message)"});
  r.push_back({"toml-duplicate-key", {{"d.toml", B + "points = 3\n"}}, "", "check d.toml", 2, {"d.toml:9:", "invalid TOML"}, "holds"});
  r.push_back({"toml-unknown-key", {{"u.toml", B + "speed = 3\n"}}, "", "check u.toml", 2, {"u.toml:9:", "trajectory.speed: unknown key"}, "holds"});
  r.push_back({"toml-unknown-table", {{"u.toml", B + "[camera]\nfov = 3\n"}}, "", "check u.toml", 2, {"u.toml:9:", "camera: unknown key"}, "holds"});
  // -- Values -----------------------------------------------------------------------------------
  r.push_back({"value-wrong-type", {{"v.toml", with(B, "length_mm = 64.4", "length_mm = \"long\"")}}, "", "check v.toml", 2,
               {"v.toml:4:13: robot.segments[0].length_mm: is a string"}, "holds"});
  r.push_back({"value-nan", {{"v.toml", with(B, "length_mm = 64.4", "length_mm = nan")}}, "", "check v.toml", 2,
               {"v.toml:4:13: robot.segments[0].length_mm: is not finite"}, "holds"});
  r.push_back({"value-inf", {{"v.toml", with(B, "duration_s = 2.0", "duration_s = inf")}}, "", "check v.toml", 2,
               {"v.toml:8:14: trajectory.duration_s: is not finite"}, "holds"});
  r.push_back({"value-out-of-range", {{"v.toml", with(B, "[robot]\n", "[robot]\nlinks = 0\n")}}, "", "check v.toml", 2,
               {"v.toml:3:9: robot.links: is 0, out of range"}, "holds"});
  r.push_back({"value-integer-overflow", {{"v.toml", with(B, "points = 50", "points = 99999999999999999999")}}, "", "check v.toml", 2,
               {"v.toml:7:", "invalid TOML"}, "holds"});
  r.push_back({"value-negative-length", {{"v.toml", with(B, "length_mm = 64.4", "length_mm = -3.0")}}, "", "check v.toml", 2,
               {"v.toml:4:13:", "out of range"}, "holds"});
  r.push_back({"robot-no-segments", {{"v.toml", "name = \"b\"\n[robot]\ndimension = 3\n"}}, "", "check v.toml", 2,
               {"robot.segments: is missing"}, "holds"});
  r.push_back({"robot-101-segments", {{"v.toml", "name = \"b\"\n[robot]\n" + repeat("[[robot.segments]]\nlength_mm = 1.0\n", 101)}}, "",
               "check v.toml", 2, {"at most 100 [[robot.segments]] tables"}, "holds"});
  r.push_back({"name-bad-characters", {{"v.toml", with(B, "\"b\"", "\"My Scene\"")}}, "", "check v.toml", 2,
               {"v.toml:1:8: name: is \"My Scene\""}, "holds"});
  r.push_back({"name-terminal-escape", {{"v.toml", with(B, "\"b\"", "\"b\\u001b[2J\\u001b[31mx\"")}}, "", "check v.toml", 2,
               {"name: is \"b\\x1b[2J\\x1b[31mx\""}, "printed the raw ESC sequences (item 11)"});
  r.push_back({"choice-terminal-escape", {{"v.toml", with(B, "kind = \"flower\"", "kind = \"\\u009b31m\\r\"")}}, "", "check v.toml", 2,
               {"unknown value \"\\u009b31m\\r\""}, "printed a raw C1 CSI and carriage return (item 11)"});
  r.push_back({"extension-shrinks-to-nothing", {{"v.toml", with(B, "length_mm = 64.4", "length_mm = 64.4\nextension_mm = [-70.0, 5.0]")}}, "",
               "check v.toml", 2, {"v.toml:5:", "shortens the 64.4 mm segment"}, "holds"});
  r.push_back({"interval-lo-above-hi", {{"v.toml", with(B, "length_mm = 64.4", "length_mm = 64.4\nbending_deg = [90.0, 10.0]")}}, "",
               "check v.toml", 2, {"v.toml:5:", "has lo > hi"}, "holds"});
  r.push_back({"ik-zero-direction", {{"v.toml", B + "[ik.secondary]\nkind = \"tip_direction\"\ndirection = [0, 0, 0]\n"}}, "",
               "check v.toml", 2, {"v.toml:11:", "is the zero vector"}, "holds"});
  r.push_back({"ik-analytic-two-segments", {{"v.toml", with(B, "[trajectory]", "[[robot.segments]]\nlength_mm = 5.0\n[ik]\nsolver = \"analytic\"\n[trajectory]")}}, "",
               "check v.toml", 2, {"ik.solver: is \"analytic\" for a robot with 2 segments"}, "holds"});
  r.push_back({"points-zero", {{"v.toml", with(B, "points = 50", "points = 0")}}, "", "check v.toml", 2,
               {"v.toml:7:10: trajectory.points: is 0, out of range"}, "holds"});
  r.push_back({"points-over-1e7", {{"v.toml", with(B, "points = 50", "points = 20000000")}}, "", "check v.toml", 2,
               {"v.toml:7:10: trajectory.points: is 20000000, out of range"}, "holds"});
  r.push_back({"points-over-memory-budget",
               {{"v.toml", "name = \"b\"\n[robot]\n" + repeat("[[robot.segments]]\nlength_mm = 5.0\n", 20) +
                               "[trajectory]\npoints = 5000000\n"}},
               "", "check v.toml", 2, {"v.toml:44:10: trajectory.points: is 5000000 points", "memory budget"},
               "ran out of memory (item 8)"});
  r.push_back({"duration-negative", {{"v.toml", with(B, "duration_s = 2.0", "duration_s = -1.0")}}, "", "check v.toml", 2,
               {"v.toml:8:14: trajectory.duration_s: is -1, out of range"}, "holds"});
  r.push_back({"authors-flower-points", {{"v.toml", with(B, "kind = \"flower\"", "kind = \"flower\"\nstyle = \"authors\"")}}, "",
               "check v.toml", 2, {"trajectory.points: is 50, not a multiple of 4"}, "holds"});
  // -- Item 1: frame and step counts --------------------------------------------------------------
  r.push_back({"run-duration-7.2e7", {{"B.toml", with(B, "duration_s = 2.0", "duration_s = 7.2e7")}}, "",
               "run B.toml -o o --size 320x180", 2,
               {"B.toml:8:14: trajectory.duration_s: is 7.2e+07 s: 2160000001 video frames at 30 fps",
                "at most 216000 frames"},
               "exit 0, PASS, \"-2147483647 frames\", a 262-byte video.mp4 (item 1)"});
  r.push_back({"render-duration-1e12", {{"B.toml", with(B, "duration_s = 2.0", "duration_s = 1e12")}}, "",
               "render B.toml -o o --size 320x180", 2, {"B.toml:8:14: trajectory.duration_s: is 1e+12 s", "at most 216000 frames"},
               "exit 0 with a broken video (item 1)"});
  r.push_back({"render-fps-override-over-frame-cap", {{"B.toml", with(B, "duration_s = 2.0", "duration_s = 1000.0")}}, "",
               "render B.toml -o o --fps 240 --size 320x180", 2,
               {"B.toml:8:14: trajectory.duration_s: is 1000 s: 240001 video frames at 240 fps (with --fps 240)"},
               "rendered 240001 frames"});
  r.push_back({"simulate-duration-7.2e7", {{"B.toml", with(B, "duration_s = 2.0", "duration_s = 7.2e7")}}, "",
               "simulate B.toml -o o", 2, {"B.toml:8:14: trajectory.duration_s: is 7.2e+07 s"},
               "internal error: std::bad_alloc (exit 3, item 8)"});
  r.push_back({"simulate-default-dynamics-over-budget", {{"B.toml", with(B, "duration_s = 2.0", "duration_s = 7000.0")}}, "",
               "simulate B.toml -o o", 2,
               {"B.toml:", "dynamics.rate_hz: is 1000 Hz over trajectory.duration_s = 7000 s: 7000001 simulation steps (with `simulate`'s default [dynamics])",
                "memory budget"},
               "hours: 7e6 steps, then the quadratic path-error scan (item 8)"});
  // -- Expressions --------------------------------------------------------------------------------
  r.push_back({"expr-syntax", {{"v.toml", expression_scene("10 +* t")}}, "", "check v.toml", 2, {"v.toml:9:5: trajectory.x:"}, "holds"});
  r.push_back({"expr-unknown-variable", {{"v.toml", expression_scene("10 + s")}}, "", "check v.toml", 2,
               {"v.toml:9:5: trajectory.x:", "Unexpected token"}, "holds"});
  r.push_back({"expr-non-finite-at-zero", {{"v.toml", expression_scene("ln(t)")}}, "", "check v.toml", 2,
               {"v.toml:9:5: trajectory.x: evaluates to a non-finite number at t = 0"}, "holds"});
  r.push_back({"expr-non-finite-after-zero", {{"v.toml", expression_scene("sqrt(3-t)")}}, "", "check v.toml", 2,
               {"v.toml:9:5: trajectory.x: evaluates to", "at t = 3.06"}, "no file, line or key: \"trajectory.x: ...\" from the IK stage (item 11)"});
  r.push_back({"expr-division-by-zero-later", {{"v.toml", expression_scene("1/(t-6)")}}, "", "check v.toml", 2,
               {"v.toml:9:5: trajectory.x: evaluates to inf at t = 6"}, "no file, line or key (item 11)"});
  r.push_back({"expr-z-on-planar", {{"v.toml", with(expression_scene("t"), "[robot]\n", "[robot]\ndimension = 2\n")}}, "",
               "check v.toml", 2, {"trajectory.z: is given for a planar robot"}, "holds"});
  r.push_back({"expr-t-range-inf", {{"v.toml", with(expression_scene("t"), "t = [0.0, 6.0]", "t = [0.0, inf]")}}, "",
               "check v.toml", 2, {"v.toml:8:", "trajectory.t: is not finite"}, "holds"});
  // -- Waypoint files -----------------------------------------------------------------------------
  r.push_back({"csv-missing", {{"w.toml", waypoint_scene("nope.csv")}}, "", "check w.toml", 2, {"w.toml:7:8: trajectory.file:", "nope.csv\" does not exist"}, "holds"});
  r.push_back({"csv-is-folder", {{"w.toml", waypoint_scene("dir.csv")}}, "mkdir dir.csv", "check w.toml", 2,
               {"w.toml:7:8: trajectory.file:", "dir.csv: is a folder"}, "\"is empty\" (item 11)"});
  r.push_back({"csv-dev-zero", {{"w.toml", waypoint_scene("/dev/zero")}}, "", "check w.toml", 2,
               {"w.toml:7:8: trajectory.file: /dev/zero: is a character device"}, "grew past 2 GB (item 6)"});
  r.push_back({"csv-fifo", {{"w.toml", waypoint_scene("p.csv")}}, "mkfifo p.csv", "check w.toml", 2,
               {"w.toml:7:8: trajectory.file:", "p.csv: is a FIFO"}, "blocked forever (item 6)"});
  r.push_back({"csv-over-64-mib", {{"w.toml", waypoint_scene("big.csv")}}, "truncate -s 65M big.csv", "check w.toml", 2,
               {"big.csv: is 68157440 bytes, over the 64 MiB limit of a waypoint file"}, "read it all (no limit)"});
  r.push_back({"csv-byte-order-mark", {{"w.toml", waypoint_scene("bom.csv")}, {"bom.csv", "\xEF\xBB\xBF" + kCsv}}, "", "check w.toml", 0, {},
               "header is \"\xEF\xBB\xBFx,y,z\" (item 11)"});
  r.push_back({"csv-crlf", {{"w.toml", waypoint_scene("crlf.csv")}, {"crlf.csv", "x,y,z\r\n10,0,60\r\n12,2,60\r\n"}}, "", "check w.toml", 0, {}, "holds"});
  r.push_back({"csv-bad-header", {{"w.toml", waypoint_scene("h.csv")}, {"h.csv", "a,b,c\n1,2,3\n"}}, "", "check w.toml", 2,
               {"h.csv:1: trajectory.file: header is \"a,b,c\""}, "holds"});
  r.push_back({"csv-not-a-number", {{"w.toml", waypoint_scene("n.csv")}, {"n.csv", "x,y,z\n1,2,3\n1,two,3\n"}}, "", "check w.toml", 2,
               {"n.csv:3: trajectory.file: value \"two\" in column 2 is not a finite number"}, "holds"});
  r.push_back({"csv-nan", {{"w.toml", waypoint_scene("n.csv")}, {"n.csv", "x,y,z\n1,2,nan\n"}}, "", "check w.toml", 2,
               {"n.csv:2:", "is not a finite number"}, "holds"});
  r.push_back({"csv-wrong-columns", {{"w.toml", waypoint_scene("c.csv")}, {"c.csv", "x,y,z\n1,2\n"}}, "", "check w.toml", 2,
               {"c.csv:2: trajectory.file: row has 2 values"}, "holds"});
  r.push_back({"csv-empty", {{"w.toml", waypoint_scene("e.csv")}, {"e.csv", ""}}, "", "check w.toml", 2, {"e.csv:1: trajectory.file: is empty"}, "holds"});
  r.push_back({"csv-header-only", {{"w.toml", waypoint_scene("e.csv")}, {"e.csv", "x,y,z\n"}}, "", "check w.toml", 2,
               {"trajectory.file: has no rows"}, "holds"});
  r.push_back({"csv-terminal-escape", {{"w.toml", waypoint_scene("t.csv")}, {"t.csv", "x,y,z\n1,\x1b[31m,3\n"}}, "", "check w.toml", 2,
               {"value \"\\x1b[31m\" in column 2"}, "printed the raw ESC sequence (item 11)"});
  // -- Dynamics and the memory budget -------------------------------------------------------------
  r.push_back({"rate-zero", {{"v.toml", B + "[dynamics]\nrate_hz = 0.0\n"}}, "", "check v.toml", 2, {"v.toml:10:11: dynamics.rate_hz: is 0, out of range"}, "holds"});
  r.push_back({"rate-over-1e6", {{"v.toml", B + "[dynamics]\nrate_hz = 2e6\n"}}, "", "check v.toml", 2, {"dynamics.rate_hz: is 2000000, out of range"}, "holds"});
  r.push_back({"rate-1e6-over-10-s", {{"v.toml", with(B, "duration_s = 2.0", "duration_s = 10.0") + "[dynamics]\nrate_hz = 1e6\n"}}, "",
               "run v.toml -o o --no-render", 2,
               {"v.toml:10:11: dynamics.rate_hz: is 1e+06 Hz over trajectory.duration_s = 10 s: 10000001 simulation steps",
                "memory budget"},
               "passed 120 s and 5.9 GB (item 8)"});
  r.push_back({"hold-over-an-hour", {{"v.toml", B + "[dynamics]\nhold_s = 4000.0\n"}}, "", "check v.toml", 2, {"dynamics.hold_s: is 4000, out of range"}, "holds"});
  r.push_back({"feedforward-without-rates", {{"v.toml", B + "[controller]\nreference_rates = false\nfeedforward = \"full\"\n"}}, "",
               "check v.toml", 2, {"controller.feedforward:"}, "holds"});
  r.push_back({"pressure-range-empty", {{"v.toml", B + "[actuator]\npressure_kpa = [50.0, 50.0]\n"}}, "", "check v.toml", 2,
               {"actuator.pressure_kpa: empty pressure range"}, "holds"});
  // -- Render settings and options ----------------------------------------------------------------
  r.push_back({"render-msaa-8", {{"v.toml", B + "[render]\nmsaa = 8\n"}}, "", "render v.toml -o o --size 320x180", 2,
               {"v.toml:10:8: render.msaa: is 8, over this renderer's maximum of 4 samples"},
               "\"msaa 8 exceeds the driver's maximum\" without file, line or key (item 11)"});
  r.push_back({"render-odd-width", {{"v.toml", B + "[render]\nwidth = 321\n"}}, "", "check v.toml", 2, {"v.toml:10:9: render.width: is 321, odd"}, "holds"});
  r.push_back({"option-size-zero", {{"B.toml", B}}, "", "render B.toml -o o --size 0x0", 2, {"render size 0x0: out of range"}, "holds"});
  r.push_back({"option-size-text", {{"B.toml", B}}, "", "render B.toml -o o --size big", 2, {"--size \"big\": expected WIDTHxHEIGHT"}, "holds"});
  r.push_back({"option-fps-zero", {{"B.toml", B}}, "", "render B.toml -o o --fps 0", 2, {"--fps 0: expected 1..240"}, "holds"});
  r.push_back({"option-fps-241", {{"B.toml", B}}, "", "run B.toml -o o --fps 241", 2, {"--fps 241: expected 1..240"}, "holds"});
  r.push_back({"option-camera-unknown", {{"B.toml", B}}, "", "render B.toml -o o --camera fisheye", 2, {"unknown camera \"fisheye\""}, "holds"});
  r.push_back({"option-golden-missing", {{"B.toml", B}}, "", "run B.toml -o o --golden nope", 2, {"--golden nope: no such folder"}, "holds"});
  r.push_back({"option-golden-no-render", {{"B.toml", B}}, "mkdir g", "run B.toml -o o --golden g --no-render", 2,
               {"--golden needs the frames"}, "holds"});
  r.push_back({"option-update-golden-alone", {{"B.toml", B}}, "", "render B.toml -o o --update-golden", 2, {"--update-golden requires --golden"}, "holds"});
  // -- Output folders (items 4, 5, 11) --------------------------------------------------------------
  r.push_back({"out-foreign-folder", {{"B.toml", B}, {"mine/thesis.tex", "precious"}}, "", "ik B.toml -o mine", 2,
               {"output folder mine: exists, is not empty and was not written by softik"}, "holds"});
  r.push_back({"out-current-folder", {{"B.toml", B}}, "", "ik B.toml -o .", 2, {"output folder .: refusing to replace this folder"}, "holds"});
  r.push_back({"out-is-a-file", {{"B.toml", B}, {"out", "x"}}, "", "ik B.toml -o out", 2, {"output folder out: exists and is not a folder"}, "holds"});
  r.push_back({"out-dangling-symlink", {{"B.toml", B}}, "ln -s nowhere out", "ik B.toml -o out", 2,
               {"output folder out: is a dangling symbolic link (to nowhere)"}, "exit 3 after the computation (item 11)"});
  r.push_back({"out-under-a-file", {{"B.toml", B}, {"notes.txt", "x"}}, "", "ik B.toml -o notes.txt/out", 2,
               {"output folder notes.txt/out: notes.txt is a file, not a folder"}, "exit 3 after the computation (item 11)"});
  r.push_back({"out-holds-the-scene", {{"out/.softik-output", "written by softik\n"}, {"out/B.toml", B}}, "", "ik out/B.toml -o out", 2,
               {"out/B.toml lies inside the output folder out, which this run would replace"},
               "deleted the scene file (item 5)"});
  r.push_back({"out-holds-the-waypoints", {{"out/.softik-output", "written by softik\n"}, {"out/w.csv", kCsv}, {"w.toml", waypoint_scene("out/w.csv")}}, "",
               "ik w.toml -o out", 2, {"out/w.csv lies inside the output folder out"}, "deleted the waypoint file (item 5)"});
  // A pressure schedule ([controller] file) and a measured record ([compare] file) are inputs too.
  const std::string pcsv = "t_s,u1_pa,u2_pa,u3_pa,kx_per_m,ky_per_m\n0,0,0,0,0,0\n0.5,1000,0,0,0.1,0\n1,0,0,0,0,0\n";
  const std::string pressures_scene = [](const std::string& pfile, const std::string& cfile) {
    std::string t = "name = \"p\"\n[robot]\ndimension = 3\nlinks = 4\n[[robot.segments]]\nlength_mm = 64.0\n"
                    "[dynamics]\nrate_hz = 25.0\n[controller]\nmode = \"pressures\"\nfile = \"" + pfile + "\"\n";
    if (!cfile.empty())
      t += "[compare]\nfile = \"" + cfile + "\"\nquantity = \"curvature\"\n";
    return t;
  }("out/p.csv", "");
  r.push_back({"out-holds-the-pressure-schedule", {{"out/.softik-output", "written by softik\n"}, {"out/p.csv", pcsv}, {"p.toml", pressures_scene}}, "",
               "simulate p.toml -o out", 2, {"out/p.csv lies inside the output folder out"}, "deleted it (item 5; the key is newer than bfece07, which refuses it as unknown)"});
  std::string compare_scene = pressures_scene;
  compare_scene.replace(compare_scene.find("out/p.csv"), 9, "p.csv");
  compare_scene += "[compare]\nfile = \"out/m.csv\"\nquantity = \"curvature\"\n";
  r.push_back({"out-holds-the-measured-record", {{"out/.softik-output", "written by softik\n"}, {"out/m.csv", pcsv}, {"p.csv", pcsv}, {"p.toml", compare_scene}}, "",
               "simulate p.toml -o out", 2, {"out/m.csv lies inside the output folder out"}, "deleted it (item 5; the key is newer than bfece07, which refuses it as unknown)"});
  r.push_back({"out-holds-the-golden-folder", {{"B.toml", B}, {"out/.softik-output", "written by softik\n"}, {"out/golden/frame_00000.png", png}}, "",
               "run B.toml -o out --golden out/golden --size 320x180", 2, {"out/golden lies inside the output folder out"},
               "deleted the golden frames (item 5)"});
  r.push_back({"out-inside-updated-golden", {{"B.toml", B}, {"g/.softik-output", "written by softik\n"}}, "",
               "render B.toml -o g/run --golden g --update-golden --size 320x180", 2,
               {"output folder g/run lies inside the golden folder g, which --update-golden replaces"}, "lost the run's folder"});
  r.push_back({"out-user-partial-folder-kept", {{"B.toml", B}, {"out.partial-77777/sub/important.txt", "x"}}, "", "ik B.toml -o out", 0, {},
               "removed the user's folder as \"stale\" (item 4)", {"out.partial-77777/sub/important.txt", "out/ik.csv"}});
  r.push_back({"out-stale-staging-removed", {{"B.toml", B}, {"out.partial-999999/.softik-staging", kStagingMarkerOf999999}, {"out.partial-999999/ik.csv", "half"}}, "",
               "ik B.toml -o out", 0, {}, "holds", {"out/ik.csv"}, {"out.partial-999999"}});
  r.push_back({"out-partial-with-output-marker-only-kept", {{"B.toml", B}, {"out.partial-999998/.softik-output", "written by softik\n"}, {"out.partial-999998/keep.txt", "x"}}, "",
               "ik B.toml -o out", 0, {}, "removed it (no staging marker, no owner check)", {"out.partial-999998/keep.txt"}});
  // -- Images (softik diff; items 6, 7) -------------------------------------------------------------
  r.push_back({"diff-missing", {{"a.png", png}}, "", "diff a.png nope.png -o d", 2, {"nope.png: no such file or folder"}, "holds"});
  r.push_back({"diff-dev-zero", {{"a.png", png}}, "", "diff a.png /dev/zero -o d", 2, {"/dev/zero: is a character device"},
               "grew past 2 GB (item 6)"});
  r.push_back({"diff-fifo", {{"a.png", png}}, "mkfifo p.png", "diff a.png p.png -o d", 2, {"p.png: is a FIFO"}, "blocked forever (item 6)"});
  r.push_back({"diff-not-png", {{"a.png", png}, {"b.png", "hello"}}, "", "diff a.png b.png -o d", 2, {"b.png: not a PNG file"}, "holds"});
  r.push_back({"diff-corrupt-png", {{"a.png", png}, {"b.png", png.substr(0, 40)}}, "", "diff a.png b.png -o d", 2, {"b.png: corrupt PNG"}, "holds"});
  r.push_back({"diff-20000x20000", {{"a.png", png}}, "", "diff a.png big.png -o d", 2,
               {"big.png: PNG of 20000x20000 = 400000000 pixels, over the limit of 33177600 pixels"}, "95 s and 4.8 GB (item 7)",
               {}, {}, [](const fs::path& dir) { std::ofstream(dir / "big.png", std::ios::binary) << big_grey_png(20000, 20000); }});
  r.push_back({"diff-file-and-folder", {{"a.png", png}}, "mkdir f", "diff a.png f -o d", 2, {"cannot compare a file with a folder"}, "holds"});
  r.push_back({"diff-size-mismatch", {{"a.png", png}, {"b.png", small_png(4, 4, 128)}}, "", "diff a.png b.png -o d", 1, {"size"}, "holds"});
  r.push_back({"diff-threshold-over-1", {{"a.png", png}}, "", "diff a.png a.png -o d --threshold 2", 2, {"--threshold"}, "holds"});
  r.push_back({"diff-negative-pixels", {{"a.png", png}}, "", "diff a.png a.png -o d --max-diff-pixels -1", 2,
               {"--max-diff-pixels: expected a pixel count (a whole number >= 0), got \"-1\""}, "a 309-digit range (item 11)"});
  r.push_back({"diff-output-holds-input", {{"d/.softik-output", "written by softik\n"}, {"d/a.png", png}}, "", "diff d/a.png d/a.png -o d", 2,
               {"d/a.png lies inside the output folder d"}, "deleted its own input (item 5)"});
  // -- The command line ---------------------------------------------------------------------------
  r.push_back({"cli-unknown-subcommand", {}, "", "fly", 2, {"A subcommand is required"}, "holds"});
  r.push_back({"cli-unknown-option", {{"B.toml", B}}, "", "ik B.toml --wings 2", 2, {"--wings"}, "holds"});
  r.push_back({"nightly-timeout-zero", {{"B.toml", B}}, "", "nightly B.toml -o n --timeout 0", 2,
               {"--timeout: expected a number of seconds > 0, got \"0\""}, "a 309-digit range (item 11)"});
  r.push_back({"nightly-jobs-zero", {{"B.toml", B}}, "", "nightly B.toml -o n --jobs 0", 2, {"--jobs"}, "holds"});
  r.push_back({"nightly-bad-shard", {{"B.toml", B}}, "", "nightly B.toml -o n --shard 3/2", 2, {"shard"}, "holds"});
  // clang-format on
  return r;
}

// [runner] -------------------------------------------------------------------------------------

std::string binary() {
  const char* env = std::getenv("SOFTIK_BAD_INPUT_BINARY");
  return env && *env ? env : SOFTIK_BINARY;
}

bool renderer_supports_msaa_8() {
  auto gl = render::GlContext::create();
  return gl.ok() && gl.value()->max_samples() >= 8;
}

// gtest prints a parameter with its id (not as 288 raw bytes).
void PrintTo(const Row& row, std::ostream* os) { *os << row.id; }

class BadInputTable : public ::testing::TestWithParam<Row> {};

TEST_P(BadInputTable, ExitCodeMessageAndNothingWritten) {
  const Row& row = GetParam();
  if (row.id == "render-msaa-8" && renderer_supports_msaa_8()) {
    GTEST_SKIP() << "this renderer supports 8 samples";
  }
  const fs::path dir = scratch_dir("bad-input", row.id);
  for (const auto& [name, text] : row.files) {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name, std::ios::binary) << text;
  }
  if (row.make) row.make(dir);
  if (!row.setup.empty()) {
    ASSERT_EQ(shell(row.setup, dir).code, 0) << row.setup;
  }
  const auto before = snapshot(dir);
  // A hang or unbounded memory is a failure too: 60 s and 6 GiB of address space are far above
  // any row's need (not under ASan, whose shadow memory needs terabytes of address space).
  const std::string limit = std::getenv("SOFTIK_SANITIZED") ? "" : "ulimit -v 6291456 && ";
  const CliRun r = shell(limit + "timeout 60 '" + binary() + "' " + row.command, dir);
  SCOPED_TRACE("before (bfece07): " + row.before + "\nstderr: " + r.err.substr(0, 2000));
  EXPECT_EQ(r.code, row.code);
  for (const std::string& f : row.fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "missing: " << f;
  // Never raw control bytes (other than newlines) or a 300-digit number.
  for (char c : r.err)
    EXPECT_FALSE((static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == 0x7f)
        << "raw control byte " << int(c) << " in stderr";
  EXPECT_FALSE(std::regex_search(r.err, std::regex("[0-9]{40}"))) << "a huge number in stderr";
  if (row.code == 2) {
    EXPECT_EQ(snapshot(dir), before) << "bad input changed the folder";
  }
  for (const std::string& p : row.must_exist) EXPECT_TRUE(fs::exists(dir / p)) << p << " was lost";
  for (const std::string& p : row.must_vanish)
    EXPECT_FALSE(fs::exists(dir / p)) << p << " is still there";
}

INSTANTIATE_TEST_SUITE_P(Issue15, BadInputTable, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& info) {
                           std::string name;
                           for (char c : info.param.id)
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

// The table covers at least the issue's 74 classes, and every class the issue names as failing.
TEST(BadInputTableSize, AtLeastTheIssuesClasses) {
  const std::vector<Row> all = rows();
  EXPECT_GE(all.size(), 74u);
  std::set<std::string> ids;
  int failing_before = 0;
  for (const Row& row : all) {
    EXPECT_TRUE(ids.insert(row.id).second) << "duplicate id " << row.id;
    failing_before += row.before != "holds" && row.before.rfind("holds ", 0) != 0;
  }
  EXPECT_GE(failing_before, 26);
}

}  // namespace
}  // namespace softik::test
