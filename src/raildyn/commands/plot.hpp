#pragma once
/// @file
/// `raildyn plot OUT [MORE...] [--format png,pdf] [--from A --to B]`: the figures of a result folder
/// (docs/guide.md "raildyn plot", docs/input.md §12).
///
/// The figures are drawn by share/raildyn/plot.py (Python 3 with matplotlib
/// and NumPy), which raildyn runs as a child process. The script is found, in
/// this order, at $RAILDYN_PLOT_SCRIPT, <dir of the raildyn executable>/share/
/// raildyn/plot.py (the build tree: CMake copies it there) and <dir>/../share/
/// raildyn/plot.py (installed: bin/raildyn, share/raildyn/plot.py). The
/// interpreter is $RAILDYN_PYTHON if set, otherwise the first of `python3` on
/// the PATH and /usr/bin/python3 that can import matplotlib and NumPy.

#include <string>
#include <vector>

namespace raildyn {

struct PlotOptions {
  std::vector<std::string> folders;  ///< the result folder OUT, then folders or CSV files overlaid on its figures
  std::string format = "png";        ///< "png", "pdf" or both, comma-separated ("png,pdf")
  std::string from, to;              ///< window shown: a time ("0.02 s") or position ("29 m"); empty: all
  int dpi = 200;                     ///< resolution of PNG figures
  bool quiet = false;                ///< no list of figures on stdout
};

/// Path of plot.py (see above). @throws InputError if it is not found.
std::string plot_script_path();

/// Runs plot.py on `options.folder`; it writes OUT/figures/ (replacing an
/// older one that it wrote: marker .raildyn-output) with the figures,
/// index.json (which figure shows which data) and the marker.
/// Returns 0, 2 (not a result folder, bad data, a figures/ folder not written
/// by raildyn plot: the script prints why) or 4 (the system refused to write:
/// the script prints why). @throws InputError if the folder or the script is
/// missing; EnvironmentError if no Python 3 with matplotlib and NumPy is found,
/// or the interpreter fails (any other exit code) or exits 0 without writing
/// figures/index.json (e.g. RAILDYN_PYTHON=/bin/true).
int plot_command(const PlotOptions& options);

}  // namespace raildyn
