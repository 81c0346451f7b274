#include "common/parameters.h"

#include <deal.II/base/exceptions.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "dem/core/error.h"

namespace anode {

namespace {
// deal.II messages span several lines; keep the information, drop the layout.
std::string one_line(const dealii::ExceptionBase& e) {
  std::ostringstream s;
  e.print_info(s);
  std::string text = s.str();
  text = std::regex_replace(text, std::regex("\\s+"), " ");
  text = std::regex_replace(text, std::regex("^ +| +$"), "");
  return text;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

void read_parameter_file(dealii::ParameterHandler& prm, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw dem::InputError(path + ": cannot open the parameter file");
  try {
    if (ends_with(path, ".json"))
      prm.parse_input_from_json(in, false);
    else
      prm.parse_input(path, "", false, false);
  } catch (const dealii::ExceptionBase& e) {
    std::string msg = one_line(e);
    // Make "Line <n> of file <f>:" read as "f:n:".
    std::smatch m;
    if (std::regex_search(msg, m, std::regex("Line <(\\d+)> of file <([^>]*)>:? ?")))
      msg = m[2].str() + ":" + m[1].str() + ": " + m.suffix().str();
    else
      msg = path + ": " + msg;
    throw dem::InputError(msg);
  } catch (const std::exception& e) {
    throw dem::InputError(path + ": " + e.what());
  }
}

void apply_override(dealii::ParameterHandler& prm, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw dem::InputError("--set '" + assignment + "': expected section/entry=value");
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '/');) parts.push_back(p);
  try {
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) prm.enter_subsection(parts[i]);
    prm.set(parts.back(), value);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) prm.leave_subsection();
  } catch (const dealii::ExceptionBase& e) {
    throw dem::InputError("--set " + assignment + ": " + one_line(e));
  }
}

dem::io::Json parameters_as_json(const dealii::ParameterHandler& prm) {
  std::ostringstream s;
  prm.print_parameters(s, dealii::ParameterHandler::ShortJSON);
  return dem::io::Json::raw(s.str());
}

void declare_real(dealii::ParameterHandler& prm, const std::string& name, double value,
                  double lo, double hi, const std::string& doc) {
  std::ostringstream v;
  v.precision(12);
  v << value;
  prm.declare_entry(name, v.str(), dealii::Patterns::Double(lo, hi), doc);
}
void declare_int(dealii::ParameterHandler& prm, const std::string& name, long value, long lo,
                 long hi, const std::string& doc) {
  prm.declare_entry(name, std::to_string(value), dealii::Patterns::Integer(int(lo), int(hi)), doc);
}
void declare_choice(dealii::ParameterHandler& prm, const std::string& name,
                    const std::string& value, const std::string& choices, const std::string& doc) {
  prm.declare_entry(name, value, dealii::Patterns::Selection(choices), doc);
}
void declare_text(dealii::ParameterHandler& prm, const std::string& name, const std::string& value,
                  const std::string& doc) {
  prm.declare_entry(name, value, dealii::Patterns::Anything(), doc);
}
void declare_bool(dealii::ParameterHandler& prm, const std::string& name, bool value,
                  const std::string& doc) {
  prm.declare_entry(name, value ? "true" : "false", dealii::Patterns::Bool(), doc);
}

}  // namespace anode
