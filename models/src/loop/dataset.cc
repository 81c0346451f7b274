#include "models/loop/dataset.h"

#include <cmath>
#include <set>

#include "dem/core/error.h"
#include "dem/io/csv_reader.h"
#include "models/loop/json_value.h"

namespace models::loop {

namespace {

struct UnitRow {
  const char* quantity;
  const char* unit;
  double factor, offset;
};

// SI = factor * value + offset. Temperatures are kept in kelvin, frequencies in Hz.
const UnitRow unit_table[] = {
    {"frequency", "Hz", 1, 0},
    {"frequency", "rad/s", 1 / (2 * M_PI), 0},
    {"temperature", "K", 1, 0},
    {"temperature", "C", 1, 273.15},
    {"coke_content", "fraction", 1, 0},
    {"coke_content", "wt%", 0.01, 0},
    {"complex_modulus", "Pa", 1, 0},
    {"complex_modulus", "kPa", 1e3, 0},
    {"complex_modulus", "MPa", 1e6, 0},
    {"storage_modulus", "Pa", 1, 0},
    {"storage_modulus", "kPa", 1e3, 0},
    {"storage_modulus", "MPa", 1e6, 0},
    {"loss_modulus", "Pa", 1, 0},
    {"loss_modulus", "kPa", 1e3, 0},
    {"loss_modulus", "MPa", 1e6, 0},
    {"pressure", "Pa", 1, 0},
    {"pressure", "kPa", 1e3, 0},
    {"pressure", "MPa", 1e6, 0},
    {"grain_diameter", "m", 1, 0},
    {"grain_diameter", "mm", 1e-3, 0},
    {"grain_diameter", "um", 1e-6, 0},
    {"solid_fraction", "fraction", 1, 0},
    {"solid_fraction", "%", 0.01, 0},
    {"resistivity", "Ohm m", 1, 0},
    {"resistivity", "uOhm m", 1e-6, 0},
    {"resistivity", "mOhm m", 1e-3, 0},
    {"resistivity", "Ohm cm", 1e-2, 0},
    {"mass_fraction", "fraction", 1, 0},
    {"mass_fraction", "wt%", 0.01, 0},
    {"sample_mass", "kg", 1, 0},
    {"sample_mass", "g", 1e-3, 0},
    {"cell_diameter", "m", 1, 0},
    {"cell_diameter", "mm", 1e-3, 0},
    {"bulk_density", "kg/m3", 1, 0},
    {"bulk_density", "g/cm3", 1e3, 0},
};

std::vector<std::string> units_of(const std::string& quantity) {
  std::vector<std::string> u;
  for (const auto& r : unit_table)
    if (quantity == r.quantity) u.push_back(r.unit);
  return u;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s;
}

QuantitySpec q(const char* name, bool output, bool required) {
  return {name, output, required, units_of(name)};
}

const JsonValue& member(const JsonValue& obj, const std::string& key, const std::string& where) {
  const JsonValue* v = obj.find(key);
  if (!v) throw dem::InputError(dem::cat(where, ": missing entry '", key, "'"));
  return *v;
}

std::string text_member(const JsonValue& obj, const std::string& key, const std::string& where) {
  const JsonValue& v = member(obj, key, where);
  if (!v.is_string() || v.text().empty())
    throw dem::InputError(dem::cat(where, ":", v.line(), ": '", key, "' must be a non-empty string"));
  return v.text();
}

}  // namespace

std::string family_name(Family f) {
  switch (f) {
    case Family::rheology: return "rheology";
    case Family::resistivity: return "resistivity";
    case Family::packing: return "packing";
  }
  return "?";
}

const std::vector<QuantitySpec>& family_quantities(Family f) {
  static const std::vector<QuantitySpec> rheology = {
      q("frequency", false, true), q("temperature", false, false), q("coke_content", false, false),
      q("complex_modulus", true, false), q("storage_modulus", true, false), q("loss_modulus", true, false)};
  static const std::vector<QuantitySpec> resistivity = {
      q("pressure", false, true), q("grain_diameter", false, true), q("temperature", false, false),
      q("solid_fraction", false, false), q("resistivity", true, true)};
  static const std::vector<QuantitySpec> packing = {
      q("mass_fraction", false, true), q("sample_mass", false, false), q("cell_diameter", false, false),
      q("bulk_density", true, true)};
  switch (f) {
    case Family::rheology: return rheology;
    case Family::resistivity: return resistivity;
    case Family::packing: return packing;
  }
  return rheology;
}

bool unit_to_si(const std::string& quantity, const std::string& unit, double& factor, double& offset) {
  for (const auto& r : unit_table)
    if (quantity == r.quantity && unit == r.unit) {
      factor = r.factor;
      offset = r.offset;
      return true;
    }
  return false;
}

const Column* Dataset::input(const std::string& quantity) const {
  for (const auto& c : inputs)
    if (c.quantity == quantity) return &c;
  return nullptr;
}

std::vector<const Column*> Dataset::inputs_of(const std::string& quantity) const {
  std::vector<const Column*> out;
  for (const auto& c : inputs)
    if (c.quantity == quantity) out.push_back(&c);
  return out;
}

Dataset read_dataset(const std::filesystem::path& directory) {
  const std::filesystem::path json_path = directory / "dataset.json";
  const std::filesystem::path csv_path = directory / "measured.csv";
  if (!std::filesystem::is_directory(directory))
    throw dem::InputError(directory.string() + ": not a directory (expected measured.csv + dataset.json)");
  for (const auto& p : {json_path, csv_path})
    if (!std::filesystem::is_regular_file(p)) throw dem::InputError(p.string() + ": file not found");
  const std::string jw = json_path.string();
  const JsonValue doc = JsonValue::parse_file(jw);
  if (!doc.is_object()) throw dem::InputError(jw + ": the document must be a JSON object");
  const dem::io::CsvFile csv(csv_path);

  Dataset d;
  d.directory = directory;
  const std::string family = text_member(doc, "family", jw);
  if (family == "rheology")
    d.family = Family::rheology;
  else if (family == "resistivity")
    d.family = Family::resistivity;
  else if (family == "packing")
    d.family = Family::packing;
  else
    throw dem::InputError(jw + ": family '" + family + "' unknown (expected rheology, resistivity or packing)");
  const auto& allowed = family_quantities(d.family);

  for (std::size_t r = 0; r < csv.n_rows(); ++r) d.lines.push_back(csv.line(r));
  std::set<std::string> declared;

  auto read_columns = [&](const char* key, bool output) {
    const JsonValue& list = member(doc, key, jw);
    if (!list.is_array() || list.elements().empty())
      throw dem::InputError(dem::cat(jw, ":", list.line(), ": '", key, "' must be a non-empty array of columns"));
    for (const JsonValue& e : list.elements()) {
      const std::string where = dem::cat(jw, ":", e.line(), ": ", key);
      if (!e.is_object()) throw dem::InputError(where + ": each entry must be an object {column, quantity, unit}");
      Column c;
      c.name = text_member(e, "column", where);
      c.quantity = text_member(e, "quantity", where);
      c.unit = text_member(e, "unit", where);
      const std::string cw = where + " column '" + c.name + "'";
      const QuantitySpec* spec = nullptr;
      for (const auto& s : allowed)
        if (s.quantity == c.quantity && s.output == output) spec = &s;
      if (!spec) {
        std::vector<std::string> names;
        for (const auto& s : allowed)
          if (s.output == output) names.push_back(s.quantity);
        throw dem::InputError(cw + ": quantity '" + c.quantity + "' is not " + (output ? "an output" : "an input") +
                              " of family " + family + " (expected one of: " + join(names) + ")");
      }
      if (!unit_to_si(c.quantity, c.unit, c.unit_factor, c.unit_offset))
        throw dem::InputError(cw + ": unit '" + c.unit + "' does not match quantity '" + c.quantity +
                              "' of family " + family + " (expected one of: " + join(spec->units) + ")");
      if (!declared.insert(c.name).second) throw dem::InputError(cw + ": column declared twice");
      const auto index = csv.find_column(c.name);
      if (!index) {
        throw dem::InputError(cw + ": no such column in " + csv_path.string() + " (header: " + join(csv.header()) +
                              ")");
      }
      for (std::size_t r = 0; r < csv.n_rows(); ++r) {
        const std::string& cell = csv.text(r, *index);
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v))
          throw dem::InputError(csv.where(r, *index) + "'" + cell + "' is not a finite number (NaN, empty or text)");
        c.values.push_back(c.unit_factor * v + c.unit_offset);
      }
      if (c.quantity == "mass_fraction") {
        const JsonValue* dm = e.find("diameter_mm");
        const JsonValue* rho = e.find("apparent_density_g_cm3");
        if (!dm || !dm->is_number() || !(dm->number() > 0))
          throw dem::InputError(cw + ": a mass fraction needs \"diameter_mm\" (> 0): the size of its class");
        if (!rho || !rho->is_number() || !(rho->number() > 0))
          throw dem::InputError(cw + ": a mass fraction needs \"apparent_density_g_cm3\" (> 0)");
        c.diameter = dm->number() * 1e-3;
        c.apparent_density = rho->number() * 1e3;
      }
      if (output) {
        const JsonValue* u = e.find("uncertainty");
        if (!u || !u->is_object())
          throw dem::InputError(cw + ": an output needs \"uncertainty\": {\"relative\": r} or {\"absolute\": s}");
        const JsonValue* rel = u->find("relative");
        const JsonValue* abs = u->find("absolute");
        Uncertainty unc;
        if ((rel != nullptr) == (abs != nullptr))
          throw dem::InputError(cw + ": uncertainty must have exactly one of 'relative' and 'absolute'");
        const JsonValue* val = rel ? rel : abs;
        if (!val->is_number() || !(val->number() > 0) || !std::isfinite(val->number()))
          throw dem::InputError(cw + ": uncertainty must be a positive number");
        unc.relative = rel != nullptr;
        unc.value = unc.relative ? val->number() : val->number() * c.unit_factor;
        for (std::size_t r = 0; r < csv.n_rows(); ++r)
          if (unc.relative && c.values[r] == 0)
            throw dem::InputError(csv.where(r, *index) + "zero measured value with a relative uncertainty");
        d.uncertainty.push_back(unc);
      }
      (output ? d.outputs : d.inputs).push_back(std::move(c));
    }
  };
  read_columns("inputs", false);
  read_columns("outputs", true);

  for (const auto& s : allowed)
    if (s.required) {
      bool found = false;
      for (const auto& c : (s.output ? d.outputs : d.inputs)) found |= c.quantity == s.quantity;
      if (!found)
        throw dem::InputError(jw + ": family " + family + " needs " + (s.output ? "an output" : "an input") +
                              " column of quantity '" + s.quantity + "' (units: " + join(s.units) + ")");
    }
  if (d.family == Family::rheology) {
    std::set<std::string> seen;
    for (const auto& c : d.outputs)
      if (!seen.insert(c.quantity).second)
        throw dem::InputError(jw + ": output quantity '" + c.quantity + "' declared twice");
  } else if (d.outputs.size() != 1) {
    throw dem::InputError(jw + ": family " + family + " takes exactly one output column");
  }
  for (std::size_t k = 1; k < d.outputs.size(); ++k)
    if (d.outputs[k].unit != d.outputs[0].unit)
      throw dem::InputError(jw + ": outputs '" + d.outputs[0].name + "' and '" + d.outputs[k].name +
                            "' must share one unit (errors are summed over outputs)");
  if (const JsonValue* cal = doc.find("calibratable")) {
    if (!cal->is_array()) throw dem::InputError(dem::cat(jw, ":", cal->line(), ": 'calibratable' must be an array"));
    for (const auto& e : cal->elements()) {
      if (!e.is_string()) throw dem::InputError(dem::cat(jw, ":", e.line(), ": 'calibratable' entries are names"));
      d.calibratable.push_back(e.text());
    }
  }
  if (const JsonValue* par = doc.find("parameters")) {
    if (!par->is_object()) throw dem::InputError(dem::cat(jw, ":", par->line(), ": 'parameters' must be an object"));
    for (const auto& m : par->members()) {
      if (!m.second.is_number() || !std::isfinite(m.second.number()))
        throw dem::InputError(dem::cat(jw, ":", m.second.line(), ": parameter '", m.first, "' must be a number"));
      d.parameters[m.first] = m.second.number();
    }
  }
  if (const JsonValue* eff = doc.find("effects")) {
    if (!eff->is_array()) throw dem::InputError(dem::cat(jw, ":", eff->line(), ": 'effects' must be an array"));
    for (const auto& e : eff->elements()) {
      if (!e.is_string()) throw dem::InputError(dem::cat(jw, ":", e.line(), ": 'effects' entries are effect names"));
      d.effects.push_back(e.text());
    }
  }
  // Undeclared numeric columns: looked at in the residual analysis.
  for (std::size_t col = 0; col < csv.header().size(); ++col) {
    const std::string& name = csv.header()[col];
    if (declared.count(name)) continue;
    Column c;
    c.name = name;
    bool numeric = csv.n_rows() > 0;
    for (std::size_t r = 0; r < csv.n_rows() && numeric; ++r) {
      const std::string& cell = csv.text(r, col);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      numeric = !cell.empty() && end == cell.c_str() + cell.size() && std::isfinite(v);
      c.values.push_back(v);
    }
    if (numeric) d.others.push_back(std::move(c));
  }
  if (d.n_rows() == 0) throw dem::InputError(csv_path.string() + ": no data rows");
  return d;
}

}  // namespace models::loop
