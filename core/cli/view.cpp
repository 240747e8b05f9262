// `ocelot view DIR`: a 3D replay of a run as one self-contained page, DIR/replay.html
// (docs/viewer.md).
//
// It draws what the run recorded (core/include/ocelot/visual_record.hpp): DIR/visual.json, the
// links' shapes, the contact points and the marker points, and DIR/visual.csv, their poses and
// positions at every trajectory row. It loads no plugin and rebuilds no setup, so viewing a run
// directory from anyone runs none of their code. It writes the poses to DIR/link_poses.csv and
// everything into the page, with three.js (from the npm registry at set-up, copied next to the
// installation by CMake) inlined, so the page opens from disk without a network.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ocelot/csv_fields.hpp"
#include "ocelot/error.hpp"
#include "ocelot/file.hpp"
#include "ocelot/output.hpp"
#include "ocelot/visual.hpp"
#include "ocelot/visual_record.hpp"
#include "view_page.hpp"

namespace fs = std::filesystem;

namespace ocelot::cli {

using csv::parseNumber;
using csv::splitFields;
using csv::trim;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, const char* format = "%.10g") {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string readText(const fs::path& path) {
  return readInputFile(path.string(), "view");
}

// ---------------------------------------------------------------------------------------------
// visual.csv (docs/output-formats.md): a header row and rows of plain numbers, time first.

struct Trajectory {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

// Complete rows only. A last line without a line end was cut while the file was written: it is
// left out with a warning, as are rows of the wrong width or with fields that are not numbers.
Trajectory readTrajectory(const fs::path& path, std::vector<std::string>& warnings) {
  const std::string shown = path.string();
  const std::string text = readText(path);
  if (text.empty()) throw Error("view: " + shown + " is empty (no header row)");
  const size_t eol = text.find('\n');
  if (eol == std::string::npos)
    throw Error("view: " + shown + " is truncated inside its header row (no line end)");
  Trajectory t;
  t.header = splitFields(text.substr(0, eol));
  if (t.header.empty() || t.header[0] != "time")
    throw Error("view: " + shown + ": the first column is '" +
                (t.header.empty() ? std::string() : t.header[0]) +
                "', expected 'time' (see docs/output-formats.md)");
  const size_t ncol = t.header.size();
  std::string cut, first_bad;
  size_t bad = 0;
  size_t pos = eol + 1;
  int line_no = 1;
  while (pos < text.size()) {
    ++line_no;
    size_t end = text.find('\n', pos);
    const bool has_eol = end != std::string::npos;
    if (!has_eol) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (trim(line).empty()) continue;
    const auto fields = splitFields(line);
    const std::string where = "line " + std::to_string(line_no) + ": " +
                              std::to_string(fields.size()) + " of " + std::to_string(ncol) +
                              " columns";
    if (!has_eol) {
      cut = where + ", no line end";
      continue;
    }
    std::vector<double> row(ncol);
    bool ok = fields.size() == ncol;
    for (size_t c = 0; c < ncol && ok; ++c) ok = parseNumber(fields[c], row[c]);
    if (!ok) {
      if (bad++ == 0) first_bad = where;
      continue;
    }
    t.rows.push_back(std::move(row));
  }
  std::string why;
  if (!cut.empty()) why = "its last line is incomplete (" + cut + ")";
  if (bad > 0)
    why += (why.empty() ? "" : "; ") + std::to_string(bad) + (bad == 1 ? " row is" : " rows are") +
           " damaged (the first at " + first_bad + ")";
  if (t.rows.empty())
    throw Error("view: " + shown + " has no complete data row" +
                (why.empty() ? std::string(" (only the header: has the run written a knot yet?)")
                             : ": " + why));
  if (!why.empty())
    warnings.push_back(shown + (cut.empty() ? " has damaged rows: " : " is truncated: ") + why +
                       "; replaying what is there, " + std::to_string(t.rows.size()) +
                       " complete rows (t = " + num(t.rows.front()[0]) + " .. " +
                       num(t.rows.back()[0]) + " s)");
  return t;
}

// ---------------------------------------------------------------------------------------------
// The page.

// A string literal for JavaScript and JSON that is also safe inside an HTML <script> element.
std::string jsString(const std::string& s) {
  std::string out;
  out.reserve(s.size() + s.size() / 16 + 2);
  out += '"';
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else if (c == 0xE2 && i + 2 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0x80 &&
                   (static_cast<unsigned char>(s[i + 2]) == 0xA8 ||
                    static_cast<unsigned char>(s[i + 2]) == 0xA9)) {
          out += static_cast<unsigned char>(s[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
          i += 2;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
  return out;
}

std::string jsonNum(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string jsonArray(const double* v, size_t n, const char* format = "%.6g") {
  std::string out = "[";
  for (size_t i = 0; i < n; ++i) out += (i ? "," : "") + jsonNum(v[i], format);
  return out + "]";
}

// The files of three.js the page needs, from OCELOT_THREE_DIR or share/ocelot/three next to the
// installation (or the build tree) of this executable.
struct ThreeJs {
  fs::path dir;
  std::vector<std::pair<std::string, std::string>> files;  // name, source
};

std::optional<fs::path> executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  return exe.parent_path();
}

ThreeJs findThreeJs() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("OCELOT_THREE_DIR"); env && *env) {
    candidates.push_back(env);
  } else if (auto dir = executableDir()) {
    candidates.push_back(*dir / ".." / "share" / "ocelot" / "three");
  }
  std::string looked;
  for (const auto& c : candidates) {
    const fs::path d = c.lexically_normal();
    looked += (looked.empty() ? "" : ", ") + d.string();
    std::error_code ec;
    if (!fs::exists(d / "three.module.js", ec) || !fs::exists(d / "OrbitControls.js", ec)) continue;
    ThreeJs t;
    t.dir = d;
    const std::string module = readText(d / "three.module.js");
    // Since r172 three.module.js imports the rest of the library from three.core.js.
    if (module.find("three.core.js") != std::string::npos) {
      if (!fs::exists(d / "three.core.js", ec))
        throw Error("view: " + (d / "three.module.js").string() +
                    " imports three.core.js, which is not in " + d.string());
      t.files.emplace_back("three.core.js", readText(d / "three.core.js"));
    }
    t.files.emplace_back("three.module.js", module);
    t.files.emplace_back("OrbitControls.js", readText(d / "OrbitControls.js"));
    return t;
  }
  throw Error(
      "view: three.js not found (looked for three.module.js and OrbitControls.js in " + looked +
      "). Install the viewer's npm packages and rebuild: 'npm ci' in " OCELOT_VIEWER_SOURCE_DIR
      " (scripts/install-deps.sh does it), then run cmake again, which copies three.js into "
      "share/ocelot/three of the build (and installs it); or point OCELOT_THREE_DIR at a folder "
      "with three.module.js, three.core.js and OrbitControls.js (node_modules/three/build and "
      "node_modules/three/examples/jsm/controls)");
}

struct Scene {
  std::vector<VisualLink> links;
  std::vector<std::string> contacts;
  std::vector<VisualPoint> points;
  std::vector<std::string> sources;  // which track each link came from, for messages
  std::vector<std::string> notes;
};

// visual.json, checked field by field: it comes from a run directory, maybe someone else's, and
// every string and number is re-emitted (escaped) into the page, never pasted.
class DescriptionReader {
 public:
  explicit DescriptionReader(std::string file) : file_(std::move(file)) {}

  Scene read(const std::string& text) const {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw Error("view: " + file_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                  std::to_string(e.mark.column + 1) + ": not valid JSON: " + e.msg);
    }
    if (!root.IsMap()) fail("", "expected an object");
    if (!root["format"] || !root["format"].IsScalar() ||
        root["format"].Scalar() != "ocelot-visual 1")
      fail("format", "expected \"ocelot-visual 1\" (written by a different ocelot?)");
    Scene scene;
    const YAML::Node links = list(root, "links");
    for (size_t i = 0; i < links.size(); ++i) {
      const std::string key = "links." + std::to_string(i);
      VisualLink l;
      l.name = string(links[i], key, "name");
      scene.sources.push_back(string(links[i], key, "source"));
      const YAML::Node shapes = list(links[i], "shapes", key);
      for (size_t k = 0; k < shapes.size(); ++k)
        l.shapes.push_back(shape(shapes[k], key + ".shapes." + std::to_string(k)));
      scene.links.push_back(std::move(l));
    }
    const YAML::Node contacts = list(root, "contacts");
    for (size_t i = 0; i < contacts.size(); ++i)
      scene.contacts.push_back(string(contacts[i], "contacts." + std::to_string(i), "name"));
    const YAML::Node points = list(root, "points");
    for (size_t i = 0; i < points.size(); ++i) {
      const std::string key = "points." + std::to_string(i);
      VisualPoint p;
      p.name = string(points[i], key, "name");
      p.label = string(points[i], key, "label");
      numbers(points[i], key, "rgba", p.rgba, 4);
      scene.points.push_back(std::move(p));
    }
    const YAML::Node notes = list(root, "notes");
    for (size_t i = 0; i < notes.size(); ++i) {
      if (!notes[i].IsScalar()) fail("notes." + std::to_string(i), "expected a string");
      scene.notes.push_back(notes[i].Scalar());
    }
    return scene;
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error("view: " + file_ + (key.empty() ? "" : ": " + key) + ": " + what);
  }
  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }
  YAML::Node list(const YAML::Node& n, const std::string& key,
                  const std::string& parent = "") const {
    if (!n.IsMap()) fail(parent, "expected an object");
    const YAML::Node v = n[key];
    if (!v || !v.IsSequence()) fail(join(parent, key), "expected a list");
    return v;
  }
  std::string string(const YAML::Node& n, const std::string& parent, const std::string& key) const {
    if (!n.IsMap()) fail(parent, "expected an object");
    const YAML::Node v = n[key];
    if (!v || !v.IsScalar()) fail(join(parent, key), "expected a string");
    return v.Scalar();
  }
  void numbers(const YAML::Node& n, const std::string& parent, const std::string& key, double* out,
               size_t count) const {
    const YAML::Node v = n[key];
    if (!v || !v.IsSequence() || v.size() != count)
      fail(join(parent, key), "expected a list of " + std::to_string(count) + " numbers");
    for (size_t i = 0; i < count; ++i)
      if (!v[i].IsScalar() || !csv::parseNumber(v[i].Scalar(), out[i]) || !std::isfinite(out[i]))
        fail(join(parent, key) + "." + std::to_string(i), "expected a finite number");
  }
  VisualShape shape(const YAML::Node& n, const std::string& key) const {
    VisualShape sh;
    const std::string type = string(n, key, "type");
    bool known = false;
    for (auto t : {VisualShape::Type::Box, VisualShape::Type::Cylinder, VisualShape::Type::Sphere,
                   VisualShape::Type::Capsule})
      if (type == visualShapeTypeName(t)) sh.type = t, known = true;
    if (!known) fail(key + ".type", "'" + type + "' is not box, cylinder, sphere or capsule");
    numbers(n, key, "size", sh.size, 3);
    numbers(n, key, "position", sh.position, 3);
    numbers(n, key, "quaternion", sh.quaternion, 4);
    numbers(n, key, "rgba", sh.rgba, 4);
    const std::string substitute = string(n, key, "substitute");
    if (substitute != "true" && substitute != "false")
      fail(key + ".substitute", "expected true or false");
    sh.substitute = substitute == "true";
    return sh;
  }
  std::string file_;
};

void replaceOnce(std::string& s, const std::string& marker, const std::string& with) {
  const size_t at = s.find(marker);
  if (at == std::string::npos) throw Error("view: page template without " + marker);
  s.replace(at, marker.size(), with);
}

struct ViewOptions {
  std::string dir;
  bool help = false;
};

ViewOptions parseViewArgs(const std::vector<std::string>& args) {
  ViewOptions o;
  for (const auto& a : args) {
    if (a == "--help" || a == "-h")
      o.help = true;
    else if (a == "--config" || a == "--set")
      throw ConfigError(
          "view: " + a +
          " is no longer taken: the viewer draws what the run recorded "
          "(DIR/visual.json and visual.csv) and loads no plugin; to view other "
          "settings, run them: ocelot run CONFIG --set ... --output DIR (see --help)");
    else if (a.rfind("--", 0) == 0)
      throw ConfigError("view: unknown option '" + a + "' (see --help)");
    else if (o.dir.empty())
      o.dir = a;
    else
      throw ConfigError("view: unexpected argument '" + a + "'");
  }
  if (!o.help && o.dir.empty()) throw ConfigError("view: missing DIR argument (see --help)");
  return o;
}

}  // namespace

int cmdView(const std::vector<std::string>& args) {
  try {
    const ViewOptions o = parseViewArgs(args);
    if (o.help) {
      std::cout
          << "usage: ocelot view DIR\n\n"
             "Writes DIR/replay.html, a page that replays the run in 3D (three.js, inlined:\n"
             "it opens from disk without a network), and DIR/link_poses.csv, the pose of\n"
             "every drawn link at every recorded row. It draws what 'ocelot run' recorded in\n"
             "DIR/visual.json (shapes, contact and marker points) and DIR/visual.csv (their\n"
             "poses per trajectory row, written as the run goes): it loads no plugin, so a\n"
             "run directory from anyone runs none of their code. A truncated visual.csv is\n"
             "replayed up to its last complete row, with a warning. See docs/viewer.md.\n";
      return 0;
    }
    const fs::path dir(o.dir);
    if (!fs::is_directory(dir))
      throw Error("view: '" + o.dir + "' is not a directory (expected the --output DIR of a run)");
    const fs::path description_path = dir / VisualRecorder::kDescriptionFile;
    const fs::path frames_path = dir / VisualRecorder::kFramesFile;
    if (!fs::exists(description_path)) {
      if (fs::exists(dir / "trajectory.csv"))
        throw Error("view: " + description_path.string() +
                    " not found: 'ocelot run' records it as the run starts, and this run has "
                    "none (an older ocelot wrote it?); run its config again to view it: ocelot "
                    "run " +
                    (dir / "config.yaml").string() + " --output NEW_DIR");
      throw Error("view: " + description_path.string() +
                  " not found: DIR must be the output folder of 'ocelot run CONFIG --output DIR'");
    }
    const Scene scene =
        DescriptionReader(description_path.string()).read(readText(description_path));
    if (scene.links.empty() && scene.points.empty())
      throw Error("view: nothing in " + description_path.string() +
                  " can be drawn: no resource or component of the run's setup implements the "
                  "visual interface (ocelot/visual.hpp), e.g. the walking robot" +
                  (scene.notes.empty() ? std::string() : "; notes: " + scene.notes.front()));
    if (!fs::exists(frames_path))
      throw Error("view: " + frames_path.string() + " not found; " + description_path.string() +
                  " names it (both are written by 'ocelot run')");
    std::vector<std::string> warnings;
    const Trajectory frames_csv = readTrajectory(frames_path, warnings);
    for (const auto& w : warnings) std::cerr << "ocelot: warning: " << w << "\n";
    const std::vector<std::string> columns =
        visualFrameColumns(scene.links, scene.contacts, scene.points);
    if (frames_csv.header != columns) {
      size_t i = 0;
      while (i < columns.size() && i < frames_csv.header.size() &&
             columns[i] == frames_csv.header[i])
        ++i;
      throw Error("view: " + frames_path.string() + " does not match " + description_path.string() +
                  ": column " + std::to_string(i + 1) + " is '" +
                  (i < frames_csv.header.size() ? frames_csv.header[i] : std::string("(none)")) +
                  "', the description implies '" +
                  (i < columns.size() ? columns[i] : std::string("(none)")) + "' (" +
                  std::to_string(frames_csv.header.size()) + " columns, expected " +
                  std::to_string(columns.size()) + ")");
    }
    const std::vector<std::string>& notes = scene.notes;
    for (const auto& n : notes) std::cerr << "ocelot: note: " << n << "\n";

    // Each row split into link poses, contacts and points.
    struct Frame {
      std::vector<double> link_poses, contacts, points;
    };
    const size_t nrow = frames_csv.rows.size();
    const size_t nl = 7 * scene.links.size(), nc = 6 * scene.contacts.size();
    std::vector<Frame> frames(nrow);
    for (size_t r = 0; r < nrow; ++r) {
      const auto& row = frames_csv.rows[r];
      frames[r].link_poses.assign(row.begin() + 1, row.begin() + 1 + nl);
      frames[r].contacts.assign(row.begin() + 1 + nl, row.begin() + 1 + nl + nc);
      frames[r].points.assign(row.begin() + 1 + nl + nc, row.end());
    }
    const Trajectory& traj = frames_csv;

    // link_poses.csv.
    {
      std::ostringstream os;
      os << "time";
      for (const auto& l : scene.links)
        for (const char* q : {"x", "y", "z", "qw", "qx", "qy", "qz"})
          os << "," << l.name << "_" << q;
      os << "\n";
      for (size_t r = 0; r < nrow; ++r) {
        os << num(traj.rows[r][0]);
        for (double v : frames[r].link_poses) os << "," << num(v);
        os << "\n";
      }
      writeFileAtomic((dir / "link_poses.csv").string(), os.str());
    }

    const ThreeJs three = findThreeJs();

    // The page's data.
    std::ostringstream js;
    js << "{\"title\":" << jsString(fs::absolute(dir).lexically_normal().filename().string())
       << ",\"dir\":" << jsString(fs::absolute(dir).lexically_normal().string())
       << ",\"visual\":" << jsString(description_path.string())
       << ",\"force_scale\":0.01,\"notes\":[";
    for (size_t i = 0; i < notes.size(); ++i) js << (i ? "," : "") << jsString(notes[i]);
    js << "],\"links\":[";
    for (size_t i = 0; i < scene.links.size(); ++i) {
      const VisualLink& l = scene.links[i];
      js << (i ? "," : "") << "{\"name\":" << jsString(l.name)
         << ",\"source\":" << jsString(scene.sources[i]) << ",\"shapes\":[";
      for (size_t s = 0; s < l.shapes.size(); ++s) {
        const VisualShape& sh = l.shapes[s];
        js << (s ? "," : "") << "{\"type\":\"" << visualShapeTypeName(sh.type)
           << "\",\"size\":" << jsonArray(sh.size, 3)
           << ",\"position\":" << jsonArray(sh.position, 3)
           << ",\"quaternion\":" << jsonArray(sh.quaternion, 4)
           << ",\"rgba\":" << jsonArray(sh.rgba, 4)
           << ",\"substitute\":" << (sh.substitute ? "true" : "false") << "}";
      }
      js << "]}";
    }
    js << "],\"contacts\":[";
    for (size_t i = 0; i < scene.contacts.size(); ++i)
      js << (i ? "," : "") << jsString(scene.contacts[i]);
    js << "],\"points\":[";
    for (size_t i = 0; i < scene.points.size(); ++i)
      js << (i ? "," : "") << "{\"name\":" << jsString(scene.points[i].name)
         << ",\"label\":" << jsString(scene.points[i].label)
         << ",\"rgba\":" << jsonArray(scene.points[i].rgba, 4) << "}";
    js << "],\"times\":[";
    for (size_t r = 0; r < nrow; ++r) js << (r ? "," : "") << jsonNum(traj.rows[r][0], "%.10g");
    js << "],\"link_poses\":[";
    for (size_t r = 0; r < nrow; ++r)
      js << (r ? "," : "") << jsonArray(frames[r].link_poses.data(), frames[r].link_poses.size());
    js << "],\"contact_frames\":[";
    for (size_t r = 0; r < nrow; ++r)
      js << (r ? "," : "") << jsonArray(frames[r].contacts.data(), frames[r].contacts.size());
    js << "],\"point_frames\":[";
    for (size_t r = 0; r < nrow; ++r)
      js << (r ? "," : "") << jsonArray(frames[r].points.data(), frames[r].points.size());
    js << "]}";

    std::string sources = "<script>window.ocelotThreeSources = {";
    for (size_t i = 0; i < three.files.size(); ++i)
      sources += (i ? ",\n" : "\n") + jsString(three.files[i].first) + ": " +
                 jsString(three.files[i].second);
    sources += "};</script>";
    std::string page = kReplayHtml;
    replaceOnce(page, "<!--ocelot:data-->",
                "<script id=\"ocelot-data\" type=\"application/json\">" + js.str() + "</script>");
    replaceOnce(page, "<!--ocelot:three-->", sources);
    replaceOnce(page, "<!--ocelot:script-->",
                std::string("<script type=\"module\">\n") + kReplayJs + "</script>");
    const fs::path page_path = dir / "replay.html";
    writeFileAtomic(page_path.string(), page);

    size_t substitutes = 0, links_with_shapes = 0;
    for (const auto& l : scene.links) {
      if (!l.shapes.empty()) ++links_with_shapes;
      if (std::any_of(l.shapes.begin(), l.shapes.end(),
                      [](const VisualShape& s) { return s.substitute; }))
        ++substitutes;
    }
    std::cout << "wrote " << (dir / "link_poses.csv").string() << ": " << scene.links.size()
              << " links x " << nrow << " rows\n"
              << "wrote " << page_path.string() << ": " << links_with_shapes << " links drawn ("
              << substitutes << " as capsules for meshes), " << scene.contacts.size()
              << " contact points, t = " << num(traj.rows.front()[0]) << " .. "
              << num(traj.rows.back()[0]) << " s; open it in a browser (three.js from "
              << three.dir.string() << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ocelot: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ocelot::cli
