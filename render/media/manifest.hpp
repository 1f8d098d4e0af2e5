#pragma once
// The files a run wrote, each with its kind. Every writer records what it wrote; the report and
// the golden step ask the manifest for a kind of file instead of scanning the output folder or
// re-deriving paths from settings. Paths are relative to the run's folder, '/'-separated.
#include <string>
#include <vector>

namespace softik::media {

enum class FileKind {
  Data,      // ik.csv, ik.json, sim.csv, sim.json (the report links them)
  Video,     // video.mp4
  Poster,    // poster.png
  KeyFrame,  // keyframes/frame_NNNNN.png
  Frame,     // frames/frame_NNNNN.png (every frame, with [render] png_frames or --png)
  Plot,      // plots/<name>.svg and plots/<name>.png (still plots at report size)
  Evidence,  // golden-diff/...: a golden-frame comparison's page, JSON and images
  Report,    // index.html, report.css, summary.json
};

struct OutputFile {
  std::string path;  // relative to the run's folder, e.g. "keyframes/frame_00010.png"
  FileKind kind = FileKind::Data;
};

// In the order written. Not thread-safe: writers on other threads report to the thread that owns
// the manifest (render_movie adds its PNGs on the drawing thread).
class Manifest {
 public:
  void add(std::string path, FileKind kind);
  const std::vector<OutputFile>& files() const { return files_; }
  // The paths of one kind, in the order added.
  std::vector<std::string> paths(FileKind kind) const;
  // The first path of a kind, "" when there is none.
  std::string first(FileKind kind) const;
  bool contains(FileKind kind) const { return !first(kind).empty(); }
  // The folder (relative) holding the files of a kind, e.g. "keyframes"; "" when there are none
  // or they lie at the top level.
  std::string folder(FileKind kind) const;

 private:
  std::vector<OutputFile> files_;
};

}  // namespace softik::media
