// The viewer's page: the template the web build makes (web/: three.js, urdf-loader and uPlot bundled into one
// HTML file, share/rmpkit/viewer.html) with a run's or a session's data put in. Used by `rmpkit view` (a replay
// written next to a run's log) and `rmpkit live --serve` (the same page served live).
//
//   rmpkit::view::RunView view = rmpkit::view::writeRunView("out/run");   // out/run/view.html
#pragma once

#include <cstddef>
#include <string>

namespace rmpkit::view {

/// The page template's path: $RMPKIT_VIEWER_PAGE, else share/rmpkit/viewer.html beside the library's folder (build
/// tree or installation). Throws Error naming where it looked and how to build it when there is none.
std::string viewerTemplatePath();

/// The viewer page with data (a JSON object's text) put in; every '<' of data written as \u003c, so that no text in
/// it (a URDF's tags) can end the page's script element. Throws Error if the template cannot be read.
std::string viewerPage(const std::string& data_json);

/// What writeRunView() wrote.
struct RunView {
  std::string path;           ///< DIR/view.html
  std::size_t bytes = 0;      ///< its size
  std::size_t rows = 0;       ///< log rows in the page
  std::size_t log_rows = 0;   ///< rows of log.csv
};

/// Writes DIR/view.html: the replay of the run in DIR from its scene.json and log.csv (the columns the viewer draws:
/// t, q, u_H, weights, P, the closest pair; at most max_rows rows, evenly thinned). Throws Error naming the file and
/// line for a missing or malformed input.
RunView writeRunView(const std::string& run_dir, std::size_t max_rows = 20000);

}  // namespace rmpkit::view
