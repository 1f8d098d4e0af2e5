// scenes/README.md's key tables from the scene schema: each block documents one table for a few
// example scenes (3D and planar robots; the trajectory kinds) and merges what they say.
#include "app/scene_readme.hpp"

#include <algorithm>
#include <map>

#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

// A scene a block documents its table for.
struct Context {
  std::string label;
  Scene scene;
};

Scene robot_scene(int dimension) {
  Scene s;
  s.robot.dimension = dimension;
  s.robot.segments = {core::SegmentSpec{}};
  return s;
}

std::vector<Context> robot_contexts() {
  return {{"3D", robot_scene(3)}, {"planar", robot_scene(2)}};
}

Context path_context(const char* label, core::TrajectoryKind kind,
                     core::FlowerStyle style = core::FlowerStyle::Rose) {
  Context c{label, robot_scene(3)};
  c.scene.trajectory.kind = kind;
  c.scene.trajectory.flower_style = style;
  return c;
}

std::vector<Context> path_contexts() {
  using K = core::TrajectoryKind;
  return {path_context("rose", K::Flower),
          path_context("authors", K::Flower, core::FlowerStyle::Authors),
          path_context("circle", K::Circle),
          path_context("helix", K::Helix),
          path_context("line", K::Line),
          path_context("expression", K::Expression),
          path_context("waypoints", K::Waypoints)};
}

std::vector<Context> pick(const std::vector<Context>& all,
                          std::initializer_list<const char*> labels) {
  std::vector<Context> out;
  for (const Context& c : all)
    if (std::find_if(labels.begin(), labels.end(), [&](const char* l) { return c.label == l; }) !=
        labels.end())
      out.push_back(c);
  return out;
}

// Which keys a block lists.
enum class Keys {
  All,       // every key that applies to one of the block's scenes
  Common,    // keys that apply to every scene of the universe
  Specific,  // keys of the block's scenes that not every scene of the universe has
};

struct Block {
  std::string id;
  std::string path;  // the table
  std::vector<Context> contexts;
  Keys keys = Keys::All;
  std::vector<Context> universe;  // for Common and Specific
};

std::vector<Block> blocks() {
  std::vector<Block> out;
  const std::vector<Context> paths = path_contexts();
  for (const SceneTable& t : scene_tables()) {
    if (t.path == "trajectory") {
      out.push_back({"trajectory", t.path, paths, Keys::Common, paths});
      out.push_back(
          {"trajectory.flower", t.path, pick(paths, {"rose", "authors"}), Keys::Specific, paths});
      out.push_back(
          {"trajectory.circle", t.path, pick(paths, {"circle", "helix"}), Keys::Specific, paths});
      out.push_back({"trajectory.line", t.path, pick(paths, {"line"}), Keys::Specific, paths});
      out.push_back(
          {"trajectory.expression", t.path, pick(paths, {"expression"}), Keys::Specific, paths});
      out.push_back(
          {"trajectory.waypoints", t.path, pick(paths, {"waypoints"}), Keys::Specific, paths});
      continue;
    }
    if (t.path == "controller" || t.path == "compare") {
      // The keys of one case only (`file` of mode = "pressures", the columns of a quantity).
      std::vector<Context> cases;
      for (int k = 0; k < 2; ++k) {
        Context c{"", robot_scene(3)};
        if (t.path == "controller") {
          c.label = k == 0 ? "closed loop" : "pressures";
          if (k == 1) c.scene.simulation.controller.mode = core::ControllerMode::Pressures;
        } else {
          c.label = k == 0 ? "curvature" : "bending_angle";
          if (k == 1) c.scene.compare.spec.quantity = core::MeasuredQuantity::BendingAngle;
        }
        cases.push_back(std::move(c));
      }
      out.push_back({t.path, t.path, cases, Keys::All, {}});
      continue;
    }
    out.push_back({t.path.empty() ? "top" : t.path,
                   t.path,
                   t.path.empty() ? pick(robot_contexts(), {"3D"}) : robot_contexts(),
                   Keys::All,
                   {}});
  }
  return out;
}

const SceneTable* table_at(const std::string& path) {
  for (const SceneTable& t : scene_tables())
    if (t.path == path) return &t;
  return nullptr;
}

std::string cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    if (c == '\n') c = ' ';
    out += c;
  }
  return out;
}

// One column's text over the contexts a key applies in: "x" when all agree, else
// "3D: x; planar: y"; with mark_subset " (helix only)" when the key applies to some of the
// block's scenes only.
std::string merge(const std::vector<std::pair<std::string, std::string>>& by_label,
                  std::size_t scenes, bool mark_subset) {
  std::vector<std::pair<std::string, std::string>> groups;  // text -> labels, in order
  for (const auto& [label, text] : by_label) {
    // (Debian 12's clang 14, the fuzz build's compiler, cannot capture a structured binding.)
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&t = text](const auto& g) { return g.first == t; });
    if (it == groups.end())
      groups.push_back({text, label});
    else
      it->second += ", " + label;
  }
  if (groups.size() == 1)
    return by_label.size() == scenes || !mark_subset
               ? groups.front().first
               : groups.front().first + " (" + groups.front().second + " only)";
  std::string out;
  for (const auto& [text, labels] : groups) out += (out.empty() ? "" : "; ") + labels + ": " + text;
  return out;
}

std::string render_block(const Block& b) {
  const SceneTable* table = table_at(b.path);
  // Rows per context, keyed by key.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<std::string, DocRow>>> rows;
  for (const Context& c : b.contexts) {
    std::string previous;
    for (const DocRow& r : table->doc(c.scene)) {
      if (std::find(order.begin(), order.end(), r.key) == order.end()) {
        auto at =
            previous.empty() ? order.begin() : std::find(order.begin(), order.end(), previous) + 1;
        order.insert(at, r.key);
      }
      rows[r.key].push_back({c.label, r});
      previous = r.key;
    }
  }
  // Keys of the universe's scenes.
  std::map<std::string, std::size_t> universe_count;
  for (const Context& c : b.universe)
    for (const DocRow& r : table->doc(c.scene)) ++universe_count[r.key];

  std::string out =
      "| key | type | unit | default | range / values | meaning |\n|---|---|---|---|---|---|\n";
  for (const std::string& key : order) {
    const auto& per = rows[key];
    const std::size_t everywhere = b.universe.size();
    if (b.keys == Keys::Common && universe_count[key] != everywhere) continue;
    if (b.keys == Keys::Specific && universe_count[key] == everywhere) continue;
    const DocRow& first = per.front().second;
    std::vector<std::pair<std::string, std::string>> defaults, ranges;
    for (const auto& [label, r] : per) {
      defaults.push_back({label, r.default_text});
      ranges.push_back({label, r.range});
      if (first.selects_case) break;  // the struct's default, not each case's
    }
    const std::size_t scenes = first.selects_case ? 1 : b.contexts.size();
    out += "| `" + key + "` | " + cell(first.type) + " | " + cell(first.unit) + " | " +
           cell(merge(defaults, scenes, true)) + " | " + cell(merge(ranges, scenes, false)) +
           " | " + cell(first.doc) + " |\n";
  }
  return out;
}

constexpr std::string_view kOpen = "<!-- schema: ";
constexpr std::string_view kClose = "<!-- /schema -->";

}  // namespace

std::vector<std::string> scene_doc_ids() {
  std::vector<std::string> ids;
  for (const Block& b : blocks()) ids.push_back(b.id);
  return ids;
}

Result<std::string> scene_doc_table(const std::string& id) {
  for (const Block& b : blocks())
    if (b.id == id) return render_block(b);
  return invalid_input("scenes/README.md: unknown schema block \"" + id + "\"");
}

Result<std::string> regenerate_scene_readme(std::string_view readme) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = readme.find(kOpen, pos);
    if (open == std::string_view::npos) break;
    const std::size_t id_end = readme.find(" -->", open);
    const std::size_t line_end = readme.find('\n', open);
    if (id_end == std::string_view::npos || line_end == std::string_view::npos)
      return invalid_input("scenes/README.md: unterminated schema marker");
    const std::string id(readme.substr(open + kOpen.size(), id_end - open - kOpen.size()));
    const std::size_t close = readme.find(kClose, line_end);
    if (close == std::string_view::npos)
      return invalid_input("scenes/README.md: schema block \"" + id + "\" has no " +
                           std::string(kClose));
    Result<std::string> table = scene_doc_table(id);
    if (!table.ok()) return table.error();
    out += readme.substr(pos, line_end + 1 - pos);
    out += table.value();
    pos = close;
  }
  out += readme.substr(pos);
  return out;
}

}  // namespace softik::app
