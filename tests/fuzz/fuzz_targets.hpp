#pragma once
// The fuzz targets, shared by the libFuzzer executables (tests/fuzz/*_fuzzer.cpp, built with
// -DSOFTIK_BUILD_FUZZERS=ON and clang) and by the replay test (corpus_replay_test.cpp), which
// runs every kept corpus file and every regression input through the same code on every ctest.
// Each target feeds its input to one parser and checks properties that must hold for any input
// (no crash is the first; the others are listed per target). Returns nullptr, or what failed.
#include <cstddef>
#include <cstdint>

namespace softik::fuzz {

// Scene loader: TOML text in, Result<Scene> out. A scene that loads must resolve to TOML that
// loads again to the same resolved TOML (the resolved form is a fixed point).
const char* scene_target(const std::uint8_t* data, std::size_t size);

// Waypoint CSV reader (through the loader, from a file): the first byte picks 2D or 3D. Loaded
// waypoints are finite; their count is the number of data rows.
const char* waypoints_target(const std::uint8_t* data, std::size_t size);

// Expression trajectories: three muparser expressions (split at '\n'), t range and sample count
// from the first bytes. When check_expression_samples() accepts all three, sample_trajectory()
// must succeed with finite points (the loader's check and the sampler agree).
const char* expression_target(const std::uint8_t* data, std::size_t size);

// PNG reader: a decoded image has 0 < w * h <= kMaxImagePixels and 4 w h bytes, and encoding it
// and decoding it again gives the same pixels.
const char* png_target(const std::uint8_t* data, std::size_t size);

// Image diff: two images of the same small size and the options from the input. Counts stay in
// [0, pixels]; an image compared with itself has no differences; the diff image has the size.
const char* image_diff_target(const std::uint8_t* data, std::size_t size);

}  // namespace softik::fuzz
