#pragma once
// The replay page of `ocelot view` (viewer/replay.html and viewer/replay.js), compiled in by
// CMake (core/cli/view_page.cpp.in) so that the executable needs only three.js at run time.
namespace ocelot::cli {

extern const char* const kReplayHtml;  // with the markers <!--ocelot:data|three|script-->
extern const char* const kReplayJs;    // the page's module script

}  // namespace ocelot::cli
