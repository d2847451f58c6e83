#include "tools/plot.hpp"

#include "core/csv_fields.hpp"

#include <algorithm>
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

}  // namespace opshock::plot
