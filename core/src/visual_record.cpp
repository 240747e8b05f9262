#include "ocelot/visual_record.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "ocelot/output.hpp"

namespace fs = std::filesystem;

namespace ocelot {

namespace {

std::string array(const double* v, size_t n) {
  std::string out = "[";
  for (size_t i = 0; i < n; ++i) out += (i ? ", " : "") + jsonNumber(v[i]);
  return out + "]";
}

}  // namespace

const char* visualShapeTypeName(VisualShape::Type type) {
  switch (type) {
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

std::vector<std::string> visualFrameColumns(const std::vector<VisualLink>& links,
                                            const std::vector<std::string>& contacts,
                                            const std::vector<VisualPoint>& points) {
  std::vector<std::string> out{"time"};
  for (const auto& l : links)
    for (const char* q : {"x", "y", "z", "qw", "qx", "qy", "qz"})
      out.push_back("link." + l.name + "_" + q);
  for (const auto& c : contacts)
    for (const char* q : {"px", "py", "pz", "fx", "fy", "fz"})
      out.push_back("contact." + c + "_" + q);
  for (const auto& p : points)
    for (const char* q : {"x", "y", "z"}) out.push_back("point." + p.name + "_" + q);
  return out;
}

VisualRecorder::VisualRecorder(const std::string& dir, const Setup& setup,
                               const std::vector<std::string>& columns)
    : dir_(dir) {
  // Resources first, the robot before the others, then components: the order of the page.
  std::vector<std::pair<std::string, const Visual*>> visuals;
  std::vector<std::string> names = setup.resources.names();
  std::stable_partition(names.begin(), names.end(),
                        [](const std::string& n) { return n == "robot"; });
  for (const auto& n : names)
    if (auto v = std::dynamic_pointer_cast<Visual>(setup.resources.get<Resource>(n, "visual")))
      visuals.emplace_back(n, v.get());
  if (setup.problem)
    for (size_t i = 0; i < setup.problem->components.size(); ++i)
      if (auto* v = dynamic_cast<const Visual*>(setup.problem->components[i].get()))
        visuals.emplace_back(setup.problem->component_names[i], v);
  for (const auto& [name, v] : visuals) {
    try {
      tracks_.push_back({name, v->visualTrack(columns)});
    } catch (const std::exception& e) {
      const std::string note = "'" + name + "' cannot be drawn: " + e.what();
      std::cerr << "ocelot: warning: " << note << " (ocelot view will not show it)\n";
      notes_.push_back(note);
      continue;
    }
    for (const auto& n : tracks_.back().track->description().notes)
      notes_.push_back(name + ": " + n);
  }
  std::vector<VisualLink> links;
  std::vector<std::string> contacts;
  std::vector<VisualPoint> points;
  for (const auto& t : tracks_) {
    const VisualDescription& d = t.track->description();
    links.insert(links.end(), d.links.begin(), d.links.end());
    contacts.insert(contacts.end(), d.contacts.begin(), d.contacts.end());
    points.insert(points.end(), d.points.begin(), d.points.end());
  }
  for (const auto& c : visualFrameColumns(links, contacts, points))
    header_ += (header_.empty() ? "" : ",") + c;
  header_ += "\n";
  writeDescription();
  flushFrames();
}

VisualRecorder::~VisualRecorder() = default;

void VisualRecorder::writeDescription() const {
  std::ostringstream os;
  os << "{\n  \"format\": \"ocelot-visual 1\",\n  \"frames\": " << jsonEscape(kFramesFile)
     << ",\n  \"links\": [";
  bool first = true;
  for (const auto& t : tracks_)
    for (const auto& l : t.track->description().links) {
      os << (first ? "" : ",") << "\n    {\"name\": " << jsonEscape(l.name)
         << ", \"source\": " << jsonEscape(t.source) << ", \"shapes\": [";
      for (size_t s = 0; s < l.shapes.size(); ++s) {
        const VisualShape& sh = l.shapes[s];
        os << (s ? ", " : "") << "{\"type\": \"" << visualShapeTypeName(sh.type)
           << "\", \"size\": " << array(sh.size, 3) << ", \"position\": " << array(sh.position, 3)
           << ", \"quaternion\": " << array(sh.quaternion, 4) << ", \"rgba\": " << array(sh.rgba, 4)
           << ", \"substitute\": " << (sh.substitute ? "true" : "false") << "}";
      }
      os << "]}";
      first = false;
    }
  os << "\n  ],\n  \"contacts\": [";
  first = true;
  for (const auto& t : tracks_)
    for (const auto& c : t.track->description().contacts) {
      os << (first ? "" : ",") << "\n    {\"name\": " << jsonEscape(c)
         << ", \"source\": " << jsonEscape(t.source) << "}";
      first = false;
    }
  os << "\n  ],\n  \"points\": [";
  first = true;
  for (const auto& t : tracks_)
    for (const auto& p : t.track->description().points) {
      os << (first ? "" : ",") << "\n    {\"name\": " << jsonEscape(p.name)
         << ", \"label\": " << jsonEscape(p.label) << ", \"rgba\": " << array(p.rgba, 4)
         << ", \"source\": " << jsonEscape(t.source) << "}";
      first = false;
    }
  os << "\n  ],\n  \"notes\": [";
  for (size_t i = 0; i < notes_.size(); ++i)
    os << (i ? "," : "") << "\n    " << jsonEscape(notes_[i]);
  os << "\n  ]\n}\n";
  writeFileAtomic((fs::path(dir_) / kDescriptionFile).string(), os.str());
}

void VisualRecorder::flushFrames() const {
  writeFileAtomic((fs::path(dir_) / kFramesFile).string(), header_ + body_);
}

void VisualRecorder::append(const std::vector<double>& times,
                            const std::vector<std::vector<double>>& knots) {
  if (failed_ || tracks_.empty()) return;
  std::ostringstream os;
  os.precision(10);
  std::vector<double> row;
  VisualFrame frame;
  const std::string* source = nullptr;
  try {
    for (size_t r = 0; r < knots.size(); ++r) {
      row.assign(1, times[r]);
      row.insert(row.end(), knots[r].begin(), knots[r].end());
      os << times[r];
      for (const auto& t : tracks_) {
        const VisualDescription& d = t.track->description();
        source = &t.source;
        frame = VisualFrame();
        t.track->frame(row.data(), frame);
        if (frame.link_poses.size() != 7 * d.links.size() ||
            frame.contacts.size() != 6 * d.contacts.size() ||
            frame.points.size() != 3 * d.points.size())
          throw Error("its frame has " + std::to_string(frame.link_poses.size()) + ", " +
                      std::to_string(frame.contacts.size()) + " and " +
                      std::to_string(frame.points.size()) +
                      " values of link poses, contacts and points; its description implies " +
                      std::to_string(7 * d.links.size()) + ", " +
                      std::to_string(6 * d.contacts.size()) + " and " +
                      std::to_string(3 * d.points.size()));
        // As trajectory.csv prints numbers; NaN (unknown) prints as "nan".
        for (const auto* values : {&frame.link_poses, &frame.contacts, &frame.points})
          for (double v : *values) os << ',' << v;
      }
      os << '\n';
    }
  } catch (const std::exception& e) {
    // The run goes on; the viewer shows the rows recorded so far.
    failed_ = true;
    const std::string note = "recording stopped at t = " + jsonNumber(row.empty() ? 0 : row[0]) +
                             " s: '" + (source ? *source : std::string("?")) +
                             "' failed: " + e.what();
    std::cerr << "ocelot: warning: " << note << "\n";
    notes_.push_back(note);
    writeDescription();
    return;
  }
  body_ += os.str();
  flushFrames();
}

void VisualRecorder::replace(const std::vector<double>& times,
                             const std::vector<std::vector<double>>& knots) {
  if (failed_ || tracks_.empty()) return;
  body_.clear();
  if (knots.empty())
    flushFrames();
  else
    append(times, knots);
}

}  // namespace ocelot
