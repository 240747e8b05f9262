#pragma once
// What `ocelot run` records for `ocelot view` (docs/output-formats.md, visual.json and
// visual.csv). Every resource and problem component of the setup that implements Visual
// (visual.hpp) is given the trajectory's columns once; the tracks' descriptions go to
// DIR/visual.json when the run starts, and each trajectory row's poses to DIR/visual.csv as the
// rows are written (atomically, like trajectory.csv). The viewer reads only these files, so it
// runs no plugin code, and a run stopped by Ctrl-C still views.
#include <memory>
#include <string>
#include <vector>

#include "ocelot/visual.hpp"

namespace ocelot {

struct Setup;

// "box", "cylinder", "sphere", "capsule": the shape types as visual.json names them.
const char* visualShapeTypeName(VisualShape::Type type);
// The columns of visual.csv for these links, contacts and points (time first).
std::vector<std::string> visualFrameColumns(const std::vector<VisualLink>& links,
                                            const std::vector<std::string>& contacts,
                                            const std::vector<VisualPoint>& points);

class VisualRecorder {
 public:
  // Writes DIR/visual.json and the header of DIR/visual.csv, also when nothing in the setup is
  // visual (the viewer then says so). A visual that cannot be drawn from `columns` (time first,
  // as trajectory.csv's header) is left out, with a note in visual.json and a warning on stderr.
  VisualRecorder(const std::string& dir, const Setup& setup,
                 const std::vector<std::string>& columns);
  ~VisualRecorder();
  VisualRecorder(const VisualRecorder&) = delete;
  VisualRecorder& operator=(const VisualRecorder&) = delete;

  // Rows as TrajectoryCsv takes them: a time and a knot vector each.
  void append(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);
  void replace(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);

  // The file names, relative to DIR.
  static constexpr const char* kDescriptionFile = "visual.json";
  static constexpr const char* kFramesFile = "visual.csv";

 private:
  struct Track {
    std::string source;  // resource or component name
    std::unique_ptr<VisualTrack> track;
  };
  void writeDescription() const;
  void flushFrames() const;

  std::string dir_;
  std::vector<Track> tracks_;
  std::vector<std::string> notes_;
  std::string header_;
  std::string body_;
  bool failed_ = false;  // a track threw: recording stopped, noted in visual.json
};

}  // namespace ocelot
