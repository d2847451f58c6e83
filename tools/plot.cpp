#include "tools/plot.hpp"

#include "core/csv_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace opshock::plot {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A whole PNG file: the signature at its start, the IEND chunk at its end (a full disk leaves
// an empty or cut file, and gnuplot does not always say so).
bool whole_png(const std::filesystem::path& png) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kEnd[12] = {0,   0,   0,    0,    'I',  'E',
                                             'N', 'D', 0xae, 0x42, 0x60, 0x82};
  std::ifstream in(png, std::ios::binary);
  unsigned char head[8] = {}, tail[12] = {};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return false;
  in.seekg(-static_cast<std::streamoff>(sizeof tail), std::ios::end);
  if (!in.read(reinterpret_cast<char*>(tail), sizeof tail)) return false;
  return std::equal(head, head + 8, kSignature) && std::equal(tail, tail + 12, kEnd);
}

// Writes `text` to `path`, checked.
void write_checked(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

void run_gnuplot(const std::string& script, const std::filesystem::path& png) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
    throw PlotUnavailable("gnuplot not found (install the Debian package gnuplot-nox); " +
                          png.filename().string() + " not written");
  const std::filesystem::path script_path = png.string() + ".gp";
  try {
    write_checked(script_path, script);
  } catch (...) {
    std::filesystem::remove(script_path);
    throw;
  }
  const std::string cmd = "gnuplot " + quoted(script_path.string()) + " 2> " +
                          quoted(script_path.string() + ".log");
  const int status = std::system(cmd.c_str());
  std::string log;
  {
    std::ifstream in(script_path.string() + ".log");
    std::stringstream ss;
    ss << in.rdbuf();
    log = ss.str();
  }
  std::filesystem::remove(script_path);
  std::filesystem::remove(script_path.string() + ".log");
  if (status != 0) throw std::runtime_error("gnuplot failed: " + log);
  if (!whole_png(png))
    throw std::runtime_error(std::string("gnuplot left no whole PNG file (a full disk?)") +
                             (log.empty() ? "" : ": " + log));
}

// The header's column names, in order.
std::vector<std::string> header_of(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("empty CSV file " + csv.filename().string());
  std::vector<std::string> names;
  std::stringstream ss(line);
  std::string name;
  while (std::getline(ss, name, ',')) names.push_back(name);
  return names;
}

int column_number(const std::vector<std::string>& header, const std::string& name,
                  const std::filesystem::path& csv) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k) + 1;
  throw std::runtime_error("plot: no column " + name + " in " + csv.filename().string());
}

// Whether any row of the csv has a positive value in one of the curves' y columns (their
// factors are positive unit conversions).
bool any_positive_value(const std::filesystem::path& csv, const std::vector<std::string>& header,
                        const std::vector<Curve>& curves) {
  std::vector<int> columns;
  for (const Curve& c : curves) columns.push_back(column_number(header, c.y_column, csv) - 1);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split_csv_fields(line);
    for (int k : columns)
      if (static_cast<std::size_t>(k) < fields.size() &&
          std::strtod(fields[static_cast<std::size_t>(k)].c_str(), nullptr) > 0.0)
        return true;
  }
  return false;
}

const char* kTerminal = "set terminal pngcairo size 1000,640 enhanced font 'Sans,11'\n";

}  // namespace

void render(const LinePlot& p) {
  const auto header = header_of(p.csv);
  std::ostringstream g;
  g << kTerminal << "set output " << quoted(p.png.string()) << "\n"
    << "set datafile separator ','\nset grid\nset key outside right top\n"
    << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.x_label) << "\nset ylabel "
    << quoted(p.y_label) << "\n";
  if (p.x_max > 0.0) g << "set xrange [0:" << p.x_max << "]\n";
  if (p.log_y && any_positive_value(p.csv, header, p.curves)) {
    g << "set logscale y\nset format y \"%g\"\n";
  } else if (p.log_y) {
    g << "set yrange [-1:1]\nset label 1 " << quoted(p.no_positive_values_note)
      << " at graph 0.5, graph 0.6 center font 'Sans,16'\n";
  }
  for (std::size_t k = 0; k < p.spans.size(); ++k)
    g << "set object " << k + 1 << " rect from " << p.spans[k].first << ", graph 0 to "
      << p.spans[k].second
      << ", graph 1 behind fillcolor rgb '#f4c7c3' fillstyle solid 0.6 noborder\n";
  for (std::size_t k = 0; k < p.markers.size(); ++k) {
    const auto& [x, label] = p.markers[k];
    g << "set arrow " << k + 1 << " from " << x << ", graph 0 to " << x
      << ", graph 1 nohead dashtype 2 linewidth 1.5 linecolor rgb 'gray30'\n"
      << "set label " << k + 2 << " " << quoted(label) << " at " << x
      << ", graph 0.97 right offset -0.5, 0 textcolor rgb 'gray30'\n";
  }
  g << "plot ";
  for (std::size_t k = 0; k < p.curves.size(); ++k) {
    const Curve& c = p.curves[k];
    g << (k ? ", " : "") << quoted(p.csv.string()) << " every ::1 using ($"
      << column_number(header, c.x_column, p.csv) << "*" << c.x_factor << "):($"
      << column_number(header, c.y_column, p.csv) << "*" << c.y_factor << ") with lines lw 2 title "
      << quoted(c.title);
  }
  g << "\n";
  run_gnuplot(g.str(), p.png);
}

MapPlot cell_map(std::vector<double> x_faces, std::vector<double> y_faces,
                 const std::vector<double>& cell_values) {
  const std::size_t nx = x_faces.size() - 1, ny = y_faces.size() - 1;
  MapPlot m;
  m.values.resize(x_faces.size() * y_faces.size());
  for (std::size_t j = 0; j <= ny; ++j)
    for (std::size_t i = 0; i <= nx; ++i)
      m.values[j * (nx + 1) + i] = cell_values[std::min(j, ny - 1) * nx + std::min(i, nx - 1)];
  m.x = std::move(x_faces);
  m.y = std::move(y_faces);
  return m;
}

void render(const MapPlot& p) {
  const std::filesystem::path data = p.png.string() + ".dat";
  {
    // gnuplot's grid format: one scan line per y, blank line between scans; pm3d with
    // corners2color takes each quadrangle's colour from its corners.
    std::ostringstream f;
    f.precision(10);
    for (std::size_t j = 0; j < p.y.size(); ++j) {
      for (std::size_t i = 0; i < p.x.size(); ++i)
        f << p.x[i] << ' ' << p.y[j] << ' ' << p.values[j * p.x.size() + i] << '\n';
      f << '\n';
    }
    try {
      write_checked(data, f.str());
    } catch (...) {
      std::filesystem::remove(data);
      throw;
    }
  }
  std::ostringstream g;
  g << kTerminal << "set output " << quoted(p.png.string()) << "\n"
    << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.x_label) << "\nset ylabel "
    << quoted(p.y_label) << "\nset cblabel " << quoted(p.value_label) << "\n"
    << "set autoscale fix\nset view map\nset size ratio -1\nset pm3d map corners2color c1\nunset key\n"
    << "set palette rgbformulae 33,13,10\n" << (p.log_scale ? "set logscale cb\n" : "")
    << "splot " << quoted(data.string()) << " using 1:2:3 with pm3d\n";
  try {
    run_gnuplot(g.str(), p.png);
  } catch (...) {
    std::filesystem::remove(data);
    throw;
  }
  std::filesystem::remove(data);
}

namespace {

// The faces of tiles around ascending centres: midpoints, and half a spacing beyond the ends.
std::vector<double> tile_faces(const std::vector<double>& c) {
  if (c.size() < 2) throw std::runtime_error("a tile map needs at least two values a side");
  std::vector<double> faces{c[0] - 0.5 * (c[1] - c[0])};
  for (std::size_t k = 0; k + 1 < c.size(); ++k) faces.push_back(0.5 * (c[k] + c[k + 1]));
  faces.push_back(c.back() + 0.5 * (c.back() - c[c.size() - 2]));
  return faces;
}

bool same_category(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Green (harmless) to dark red (severe), for n categories.
std::string category_colour(std::size_t k, std::size_t n) {
  static const char* kColours[] = {"#1a9850", "#a6d96a", "#fee08b", "#f46d43", "#a50026"};
  return kColours[n < 2 ? 0 : std::min<std::size_t>(k * 4 / (n - 1), 4)];
}

}  // namespace

std::string literal_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~')
      out += '\\';
    out += c;
  }
  return out;
}

void render(const TileMap& p) {
  const std::size_t nx = p.x_values.size(), ny = p.y_values.size();
  if (p.values.size() != nx * ny)
    throw std::runtime_error("a tile map's values do not fill its grid");
  const std::vector<double> xf = tile_faces(p.x_values), yf = tile_faces(p.y_values);
  const bool categorical = !p.categories.empty();
  const auto has_value = [&](double v) { return std::isfinite(v) && (!p.log_scale || v > 0.0); };
  // Rows "x_low x_high y_low y_high value x y" of the tiles with and without a value (x, y:
  // the point's own values, where its dot goes, which is not its tile's centre when the
  // values are unevenly spaced), and the boundary segments "x y dx dy" on each tile's right
  // and top faces.
  std::ostringstream tiles, missing, lines;
  for (std::ostringstream* out : {&tiles, &missing, &lines}) out->precision(17);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = p.values[j * nx + i];
      std::ostringstream& out = has_value(v) ? tiles : missing;
      out << xf[i] << ' ' << xf[i + 1] << ' ' << yf[j] << ' ' << yf[j + 1] << ' '
          << (has_value(v) ? v : 0.0) << ' ' << p.x_values[i] << ' ' << p.y_values[j] << '\n';
      if (!categorical) continue;
      if (i + 1 < nx && !same_category(v, p.values[j * nx + i + 1]))
        lines << xf[i + 1] << ' ' << yf[j] << " 0 " << yf[j + 1] - yf[j] << '\n';
      if (j + 1 < ny && !same_category(v, p.values[(j + 1) * nx + i]))
        lines << xf[i] << ' ' << yf[j + 1] << ' ' << xf[i + 1] - xf[i] << " 0\n";
    }
  std::ostringstream g;
  g.precision(17);
  g << kTerminal << "set output " << quoted(p.png.string()) << "\n"
    << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.x_label) << "\nset ylabel "
    << quoted(p.y_label) << "\nset cblabel " << quoted(p.value_label) << "\n"
    << "set xrange [" << xf.front() << ":" << xf.back() << "]\nset yrange [" << yf.front()
    << ":" << yf.back() << "]\nunset key\nset rmargin 24\n";
  if (categorical) {
    const std::size_t n = p.categories.size();
    g << "set palette defined (";
    for (std::size_t k = 0; k < n; ++k)
      g << (k ? ", " : "") << k << " '" << category_colour(k, n) << "'";
    g << ")\nset palette maxcolors " << n << "\nset cbrange [-0.5:" << double(n) - 0.5
      << "]\nset cbtics (";
    for (std::size_t k = 0; k < n; ++k) g << (k ? ", " : "") << quoted(p.categories[k]) << " " << k;
    g << ")\n";
  } else {
    g << "set palette rgbformulae 33,13,10\n" << (p.log_scale ? "set logscale cb\n" : "");
  }
  const auto block = [](const std::string& name, const std::string& data) {
    return "$" + name + " << EOD\n" + data + "EOD\n";
  };
  g << block("tiles", tiles.str()) << block("missing", missing.str())
    << block("lines", lines.str());
  const char* box = "using (($1+$2)/2):(($3+$4)/2):1:2:3:4";
  const char* dot = "using 6:7 with points pt 7 ps 0.5 lc rgb 'black'";
  std::vector<std::string> parts;
  if (!tiles.str().empty()) {
    parts.push_back(std::string("$tiles ") + box +
                    ":5 with boxxyerror fs solid 1.0 noborder lc palette");
    parts.push_back(std::string("$tiles ") + dot);
  }
  if (!missing.str().empty()) {
    parts.push_back(std::string("$missing ") + box +
                    " with boxxyerror fs solid 1.0 noborder lc rgb '#bbbbbb'");
    parts.push_back(std::string("$missing ") + dot);
  }
  if (!lines.str().empty())
    parts.push_back("$lines using 1:2:3:4 with vectors nohead lw 3 lc rgb 'black'");
  g << "plot ";
  for (std::size_t k = 0; k < parts.size(); ++k) g << (k ? ", " : "") << parts[k];
  g << "\n";
  run_gnuplot(g.str(), p.png);
}

namespace {

template <class Plot>
std::vector<std::string> render_each(const std::vector<Plot>& plots, const std::string& command,
                                     bool quiet) {
  std::vector<std::string> warnings;
  const auto warn = [&](const std::string& text) {
    warnings.push_back(text);
    if (!quiet) std::cerr << "opshock " << command << ": warning: " << text << "\n";
  };
  for (const Plot& p : plots) {
    try {
      render(p);
    } catch (const PlotUnavailable& e) {
      warn(std::string(e.what()) + " (no plot written)");
      break;
    } catch (const std::exception& e) {
      std::error_code ignored;
      std::filesystem::remove(p.png, ignored);  // no empty or partial PNG
      warn(p.png.filename().string() + ": " + e.what());
    }
  }
  return warnings;
}

}  // namespace

std::vector<std::string> render_all(const std::vector<LinePlot>& plots, const std::string& command,
                                    bool quiet) {
  return render_each(plots, command, quiet);
}

std::vector<std::string> render_all(const std::vector<MapPlot>& plots, const std::string& command,
                                    bool quiet) {
  return render_each(plots, command, quiet);
}
std::vector<std::string> render_all(const std::vector<TileMap>& plots, const std::string& command,
                                    bool quiet) {
  return render_each(plots, command, quiet);
}

}  // namespace opshock::plot
