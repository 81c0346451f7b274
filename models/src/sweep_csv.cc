#include "models/sweep_csv.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dem/core/error.h"

namespace models {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

std::vector<SweepRow> read_sweep_csv(const std::filesystem::path& path, const SweepFilter& filter) {
  std::ifstream in(path);
  if (!in) throw dem::InputError(dem::cat(path.string(), ": cannot open the sweep file"));
  std::string line;
  int number = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split(t);
    break;
  }
  if (header.empty()) throw dem::InputError(dem::cat(path.string(), ": no header line (only comments or empty)"));
  const int header_line = number;
  std::map<std::string, int> column;
  for (std::size_t k = 0; k < header.size(); ++k) column[header[k]] = int(k);
  const auto has = [&](const char* name) { return column.count(name) > 0; };
  const auto where = [&](int n) { return dem::cat(path.string(), ":", n, ": "); };
  if (!has("frequency_Hz"))
    throw dem::InputError(where(header_line) + "missing column 'frequency_Hz' (the header must name frequency_Hz "
                          "and either G_storage_Pa + G_loss_Pa or G_star_Pa + phase_angle_deg)");
  const bool cartesian = has("G_storage_Pa") && has("G_loss_Pa");
  const bool polar = has("G_star_Pa") && has("phase_angle_deg");
  if (!cartesian && !polar) {
    std::string missing;
    for (const char* c : {"G_storage_Pa", "G_loss_Pa", "G_star_Pa", "phase_angle_deg"})
      if (!has(c)) missing += std::string(missing.empty() ? "" : ", ") + c;
    throw dem::InputError(where(header_line) + "missing columns: need G_storage_Pa + G_loss_Pa or G_star_Pa + "
                          "phase_angle_deg (missing: " + missing + ")");
  }

  std::vector<SweepRow> rows;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = split(t);
    if (cells.size() > header.size())
      throw dem::InputError(dem::cat(where(number), cells.size(), " cells but the header has ", header.size()));
    const auto text = [&](const char* name) -> std::string {
      if (!has(name)) return "";
      const int k = column[name];
      return k < int(cells.size()) ? cells[k] : "";
    };
    const auto value = [&](const char* name) -> double {
      const std::string s = text(name);
      if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v))
        throw dem::InputError(dem::cat(where(number), "column '", name, "': '", s, "' is not a finite number"));
      return v;
    };
    SweepRow row;
    row.line = number;
    row.material = text("material");
    row.temperature = value("temperature_C");
    // Rows the filter drops are only checked for well-formed numbers.
    const double f = value("frequency_Hz");
    const double g1 = value("G_storage_Pa"), g2 = value("G_loss_Pa");
    const double gs = value("G_star_Pa"), delta = value("phase_angle_deg");
    if (!filter.material.empty() && row.material != filter.material) continue;
    if (!std::isnan(filter.temperature) && !(std::abs(row.temperature - filter.temperature) < 1e-9)) continue;
    if (std::isnan(f)) throw dem::InputError(where(number) + "column 'frequency_Hz' is empty");
    if (f <= 0) throw dem::InputError(dem::cat(where(number), "frequency_Hz = ", f, " must be > 0"));
    for (const auto& [name, v] : {std::pair<const char*, double>{"G_storage_Pa", g1}, {"G_loss_Pa", g2}, {"G_star_Pa", gs}})
      if (!std::isnan(v) && v <= 0)
        throw dem::InputError(dem::cat(where(number), name, " = ", v, " Pa: moduli must be > 0"));
    if (!std::isnan(delta) && (delta <= 0 || delta >= 90))
      throw dem::InputError(dem::cat(where(number), "phase_angle_deg = ", delta,
                                     " must be in (0, 90) deg for a Burger's fit (G' > 0, G'' > 0)"));
    if (!std::isnan(g1) && !std::isnan(g2)) {
      row.point = {f, g1, g2};
    } else if (!std::isnan(gs) && !std::isnan(delta)) {
      row.point = SweepPoint::from_polar(f, gs, delta * M_PI / 180);
    } else {
      throw dem::InputError(dem::cat(where(number), "f = ", f, " Hz has neither G_storage_Pa + G_loss_Pa nor "
                                     "G_star_Pa + phase_angle_deg (empty cells)"));
    }
    rows.push_back(row);
  }
  if (rows.empty())
    throw dem::InputError(dem::cat(path.string(), ": no sweep rows",
                                   filter.material.empty() && std::isnan(filter.temperature)
                                       ? std::string("")
                                       : dem::cat(" match material '", filter.material, "', temperature ",
                                                  filter.temperature, " C")));
  std::set<std::string> materials;
  std::set<double> temperatures;
  for (const auto& r : rows) {
    materials.insert(r.material);
    if (!std::isnan(r.temperature)) temperatures.insert(r.temperature);
  }
  if (materials.size() > 1)
    throw dem::InputError(dem::cat(path.string(), ": rows of ", materials.size(),
                                   " materials; select one (material filter)"));
  if (temperatures.size() > 1)
    throw dem::InputError(dem::cat(path.string(), ": rows at ", temperatures.size(),
                                   " temperatures; a Burger's fit is per temperature (select one)"));
  return rows;
}

std::vector<SweepPoint> points(const std::vector<SweepRow>& rows) {
  std::vector<SweepPoint> p;
  for (const auto& r : rows) p.push_back(r.point);
  return p;
}

}  // namespace models
