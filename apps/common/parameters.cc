#include "common/parameters.h"

#include <deal.II/base/exceptions.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "common/command.h"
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

// JSON: walk the tree ourselves so that an error names the entry ("Particles/count"), which
// deal.II's own JSON reader does not.
void read_json(dealii::ParameterHandler& prm, const std::string& path, std::istream& in) {
  boost::property_tree::ptree tree;
  try {
    boost::property_tree::read_json(in, tree);
  } catch (const boost::property_tree::json_parser_error& e) {
    throw dem::InputError(path + ":" + std::to_string(e.line()) + ": not valid JSON: " + e.message());
  }
  std::function<void(const boost::property_tree::ptree&, const std::string&)> walk =
      [&](const boost::property_tree::ptree& node, const std::string& where) {
        for (const auto& [key, child] : node) {
          const std::string name = where.empty() ? key : where + "/" + key;
          // deal.II's JSON layout may wrap values as {"value": ...}; accept both.
          const bool leaf = child.empty() || (child.size() == 1 && child.count("value") == 1);
          if (!leaf) {
            try {
              prm.enter_subsection(key);
            } catch (const dealii::ExceptionBase&) {
              throw dem::InputError(path + ": unknown section '" + name + "'");
            }
            walk(child, name);
            prm.leave_subsection();
            continue;
          }
          const std::string value = child.empty() ? child.data() : child.get<std::string>("value");
          try {
            prm.set(key, value);
          } catch (const dealii::ExceptionBase& e) {
            throw dem::InputError(path + ": entry '" + name + "': " + one_line(e));
          }
        }
      };
  walk(tree, "");
}

void read_parameter_file(dealii::ParameterHandler& prm, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw dem::InputError(path + ": cannot open the parameter file");
  try {
    if (ends_with(path, ".json"))
      read_json(prm, path, in);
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
  } catch (const dem::InputError&) {
    throw;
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

void declare_output_directory(dealii::ParameterHandler& prm, const std::string& default_directory,
                              const std::string& help) {
  prm.enter_subsection("Output");
  declare_text(prm, "directory", default_directory, help);
  prm.leave_subsection();
}

std::filesystem::path read_output_directory(dealii::ParameterHandler& prm, const CommandContext& context) {
  prm.enter_subsection("Output");
  const std::filesystem::path directory =
      context.output.empty() ? std::filesystem::path(prm.get("directory")) : context.output;
  prm.leave_subsection();
  if (directory.empty()) throw dem::InputError("Output/directory is empty");
  return directory;
}

}  // namespace anode
