// Minimal "--name value" option parsing shared by the command-line tools.
#pragma once
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace fmp::host {

class Args {
 public:
  // Parses argv[first..]; `flags` take no value, every other option takes one.
  Args(int argc, char** argv, int first, const std::set<std::string>& known,
       const std::set<std::string>& flags = {}) {
    for (int i = first; i < argc; ++i) {
      std::string a = argv[i];
      if (a.rfind("--", 0) != 0) {
        positional_.push_back(a);
        continue;
      }
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      } else if (!flags.count(name)) {
        if (i + 1 >= argc) throw std::runtime_error("option --" + name + " needs a value");
        value = argv[++i];
      }
      if (!known.count(name) && !flags.count(name))
        throw std::runtime_error("unknown option --" + name);
      values_[name] = value;
    }
  }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string str(const std::string& name, const std::string& fallback = "") const {
    auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  double number(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    return parse_number(name, str(name));
  }
  double required_number(const std::string& name) const {
    if (!has(name)) throw std::runtime_error("missing required option --" + name);
    return parse_number(name, str(name));
  }
  long integer(const std::string& name, long fallback, long lo, long hi) const {
    if (!has(name)) return fallback;
    const std::string& s = values_.at(name);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') throw std::runtime_error("--" + name + ": '" + s + "' is not an integer");
    if (v < lo || v > hi)
      throw std::runtime_error("--" + name + ": " + s + " is outside [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "]");
    return v;
  }
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  static double parse_number(const std::string& name, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || v != v || v - v != 0)
      throw std::runtime_error("--" + name + ": '" + s + "' is not a finite number");
    return v;
  }
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace fmp::host
