// `ocelot view DIR`: a 3D replay of a run as one self-contained page, DIR/replay.html
// (docs/viewer.md).
//
// The setup of the run is rebuilt from DIR/config.yaml through the plugin registry; every
// resource and problem component that implements ocelot::Visual (ocelot/visual.hpp) gets the
// trajectory's columns and turns each row into link poses, contact points and forces, and marker
// points. This file knows none of them: it writes the poses to DIR/link_poses.csv and everything
// into the page, with three.js (from the npm registry at set-up, copied next to the installation
// by CMake) inlined, so the page opens from disk without a network.
#include <unistd.h>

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
#include "ocelot/config.hpp"
#include "ocelot/csv_fields.hpp"
#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/visual.hpp"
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("view: cannot read " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// trajectory.csv (docs/output-formats.md): a header row and rows of plain numbers.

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
// Config errors name "file:line:column"; the dotted key there (e.g. robot.urdf) is clearer.

bool findKey(const YAML::Node& n, int line, int col, const std::string& prefix, std::string& out) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key =
          prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
      const YAML::Mark mk = it->first.Mark(), mv = it->second.Mark();
      if ((mk.line == line && mk.column == col) ||
          (it->second.IsScalar() && mv.line == line && mv.column == col)) {
        out = key;
        return true;
      }
      if (findKey(it->second, line, col, key, out)) return true;
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string key = prefix + "." + std::to_string(i);
      if (n[i].IsScalar() && n[i].Mark().line == line && n[i].Mark().column == col) {
        out = key;
        return true;
      }
      if (findKey(n[i], line, col, key, out)) return true;
    }
  }
  return false;
}

std::string keyAt(const Config& c, const std::string& message) {
  if (message.compare(0, c.file.size() + 1, c.file + ":") != 0) return "";
  int line = 0, col = 0;
  if (std::sscanf(message.c_str() + c.file.size() + 1, "%d:%d", &line, &col) != 2) return "";
  std::string key;
  return findKey(c.root, line - 1, col - 1, "", key) ? key : "";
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

const char* shapeTypeName(VisualShape::Type t) {
  switch (t) {
    case VisualShape::Type::Box:
      return "box";
    case VisualShape::Type::Cylinder:
      return "cylinder";
    case VisualShape::Type::Sphere:
      return "sphere";
    case VisualShape::Type::Capsule:
      return "capsule";
  }
  return "box";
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
};

void replaceOnce(std::string& s, const std::string& marker, const std::string& with) {
  const size_t at = s.find(marker);
  if (at == std::string::npos) throw Error("view: page template without " + marker);
  s.replace(at, marker.size(), with);
}

struct ViewOptions {
  std::string dir;
  std::string config;
  std::vector<std::string> sets;
  bool help = false;
};

ViewOptions parseViewArgs(const std::vector<std::string>& args) {
  ViewOptions o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw ConfigError("view: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h")
      o.help = true;
    else if (a == "--config")
      o.config = value();
    else if (a == "--set")
      o.sets.push_back(value());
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
          << "usage: ocelot view DIR [--config CONFIG] [--set a.b.c=VALUE]...\n\n"
             "Writes DIR/replay.html, a page that replays the run in 3D (three.js, inlined:\n"
             "it opens from disk without a network), and DIR/link_poses.csv, the pose of\n"
             "every drawn link at every row of DIR/trajectory.csv. The run's setup is rebuilt\n"
             "from DIR/config.yaml, which 'ocelot run' writes; --config gives the config of a\n"
             "run that has none (with the run's --set overrides). A truncated trajectory is\n"
             "replayed up to its last complete row, with a warning. See docs/viewer.md.\n";
      return 0;
    }
    const fs::path dir(o.dir);
    if (!fs::is_directory(dir))
      throw Error("view: '" + o.dir + "' is not a directory (expected the --output DIR of a run)");
    const fs::path traj_path = dir / "trajectory.csv";
    if (!fs::exists(traj_path))
      throw Error("view: " + traj_path.string() +
                  " not found: DIR must be the output folder of 'ocelot run CONFIG --output DIR'");
    std::vector<std::string> warnings;
    const Trajectory traj = readTrajectory(traj_path, warnings);
    for (const auto& w : warnings) std::cerr << "ocelot: warning: " << w << "\n";

    // The run's setup.
    const std::string config_path = o.config.empty() ? (dir / "config.yaml").string() : o.config;
    if (o.config.empty() && !fs::exists(config_path))
      throw Error("view: " + config_path +
                  " not found: it is written by 'ocelot run'; for a run without it give the "
                  "run's config: ocelot view DIR --config CONFIG [--set a.b.c=VALUE]...");
    Config c = loadConfig(config_path);
    for (const auto& s : o.sets) applyOverride(c, s);
    PluginRegistry registry;
    registry.setSearchPath(configPluginDirs(c));
    registry.loadAll();
    Setup setup;
    try {
      setup = buildSetup(c, registry);
    } catch (const ConfigError& e) {
      const std::string key = keyAt(c, e.what());
      throw Error("view: cannot rebuild the run's setup from " + config_path +
                  (key.empty() ? std::string() : " (config key " + key + ")") +
                  "; has a file it names moved or changed since the run? " + e.what());
    }

    // Everything that can show itself: resources (the robot first), then components.
    std::vector<std::pair<std::string, const Visual*>> visuals;
    std::vector<std::string> names = setup.resources.names();
    std::stable_partition(names.begin(), names.end(),
                          [](const std::string& n) { return n == "robot"; });
    for (const auto& n : names)
      if (auto v = std::dynamic_pointer_cast<Visual>(setup.resources.get<Resource>(n, "view")))
        visuals.emplace_back(n, v.get());
    for (size_t i = 0; i < setup.problem->components.size(); ++i)
      if (auto* v = dynamic_cast<const Visual*>(setup.problem->components[i].get()))
        visuals.emplace_back(setup.problem->component_names[i], v);
    std::vector<std::unique_ptr<VisualTrack>> tracks;
    Scene scene;
    std::vector<std::string> notes;
    for (const auto& [name, v] : visuals) {
      try {
        tracks.push_back(v->visualTrack(traj.header));
      } catch (const std::exception& e) {
        throw Error("view: '" + name + "' cannot be drawn from " + traj_path.string() + ": " +
                    e.what());
      }
      const VisualDescription& d = tracks.back()->description();
      for (const auto& l : d.links) {
        scene.links.push_back(l);
        scene.sources.push_back(name);
      }
      for (const auto& ct : d.contacts) scene.contacts.push_back(ct);
      for (const auto& p : d.points) scene.points.push_back(p);
      for (const auto& n : d.notes) notes.push_back(name + ": " + n);
    }
    if (scene.links.empty() && scene.points.empty())
      throw Error("view: nothing in " + config_path +
                  " can be drawn: no resource or component of the setup implements the visual "
                  "interface (ocelot/visual.hpp), e.g. the walking robot");
    for (const auto& n : notes) std::cerr << "ocelot: note: " << n << "\n";

    // Poses of every row.
    const size_t nrow = traj.rows.size();
    std::vector<VisualFrame> frames(nrow);
    for (size_t r = 0; r < nrow; ++r) {
      VisualFrame all;
      for (const auto& t : tracks) {
        VisualFrame f;
        t->frame(traj.rows[r].data(), f);
        all.link_poses.insert(all.link_poses.end(), f.link_poses.begin(), f.link_poses.end());
        all.contacts.insert(all.contacts.end(), f.contacts.begin(), f.contacts.end());
        all.points.insert(all.points.end(), f.points.begin(), f.points.end());
      }
      frames[r] = std::move(all);
    }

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
       << ",\"config\":" << jsString(config_path) << ",\"force_scale\":0.01,\"notes\":[";
    for (size_t i = 0; i < notes.size(); ++i) js << (i ? "," : "") << jsString(notes[i]);
    js << "],\"links\":[";
    for (size_t i = 0; i < scene.links.size(); ++i) {
      const VisualLink& l = scene.links[i];
      js << (i ? "," : "") << "{\"name\":" << jsString(l.name)
         << ",\"source\":" << jsString(scene.sources[i]) << ",\"shapes\":[";
      for (size_t s = 0; s < l.shapes.size(); ++s) {
        const VisualShape& sh = l.shapes[s];
        js << (s ? "," : "") << "{\"type\":\"" << shapeTypeName(sh.type)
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
