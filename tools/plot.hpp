#pragma once
// PNG plots through gnuplot (Debian: gnuplot-nox, pngcairo terminal): line plots of CSV
// columns and colour maps of fields on the slider's tensor grid. A missing gnuplot is a
// PlotUnavailable exception the commands report as a warning: the CSV results stand alone.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock::plot {

struct PlotUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One curve: columns of a CSV file with a header row, named by header (e.g. "time_s").
struct Curve {
  std::string x_column;
  std::string y_column;
  std::string title;
  double x_factor = 1.0;  // plotted value = column * factor (unit conversion for display)
  double y_factor = 1.0;
};

struct LinePlot {
  std::filesystem::path csv;
  std::filesystem::path png;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Curve> curves;
  double x_max = 0.0;   // > 0: the x axis ends there (plotted units)
  bool log_y = false;   // logarithmic y axis (spectra)
  // A log_y plot none of whose values is positive (nothing to draw on a log axis) is drawn on a
  // linear axis with this note in its middle (e.g. "no contact in this run").
  std::string no_positive_values_note = "no positive values";
  // Events marked as dashed vertical lines at x (plotted units), each with its label.
  std::vector<std::pair<double, std::string>> markers = {};
  // Spans [x0, x1] (plotted units) shaded behind the curves, e.g. impacts.
  std::vector<std::pair<double, double>> spans = {};
};

// A scalar field on a tensor grid of nodes: values[j * x.size() + i] at (x[i], y[j]); each
// quadrangle is coloured by its lower-left node (see cell_map for cell data).
struct MapPlot {
  std::filesystem::path png;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string value_label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> values;
  bool log_scale = false;
};

// A MapPlot of cell values (values[j * nx + i] of cell i, j) on a grid with faces x_faces
// (nx + 1) and y_faces (ny + 1): every cell is drawn as its own rectangle.
MapPlot cell_map(std::vector<double> x_faces, std::vector<double> y_faces,
                 const std::vector<double>& cell_values);

// Values at the points of a 2-D grid (a study of two keys), x_values[i] and y_values[j]
// ascending and not necessarily evenly spaced: each point is drawn as a tile reaching halfway
// to its neighbours (as far beyond the first and last points), with a dot at the point's own
// values (not the tile's centre, where the spacing is uneven). values[j * nx + i]; NaN: the
// point has no result (a grey tile). With `categories`, values are indices into them (a
// discrete colour scale from first to last, e.g. outcomes from harmless to severe) and thick
// lines mark the boundaries between tiles of different categories.
struct TileMap {
  std::filesystem::path png;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string value_label;
  std::vector<double> x_values;
  std::vector<double> y_values;
  std::vector<double> values;
  std::vector<std::string> categories;
  bool log_scale = false;  // colour scale (values must then be positive; others drawn grey)
};

// `text` shown as it is in a plot's title or label (gnuplot's enhanced text would otherwise
// take "_" in "shock.amplitude_G" for a subscript).
std::string literal_text(const std::string& text);

// Renders with gnuplot; throws PlotUnavailable when gnuplot cannot be run and
// std::runtime_error when it fails.
void render(const LinePlot& plot);
void render(const MapPlot& plot);
void render(const TileMap& plot);

// Plots are a view of results that are already written: renders each plot on its own, and a
// plot that cannot be drawn (gnuplot missing or failing, a CSV it cannot read) leaves no PNG
// and becomes a warning ("PNG: reason"; one warning when gnuplot is missing), printed to
// stderr as "opshock COMMAND: warning: ..." unless `quiet`, while the other plots are still
// drawn. Returns the warnings (e.g. for a summary's "warnings").
std::vector<std::string> render_all(const std::vector<LinePlot>& plots, const std::string& command,
                                    bool quiet);
std::vector<std::string> render_all(const std::vector<MapPlot>& plots, const std::string& command,
                                    bool quiet);
std::vector<std::string> render_all(const std::vector<TileMap>& plots, const std::string& command,
                                    bool quiet);

}  // namespace opshock::plot
