// "--name value" / "--name=value" option parsing shared by the command-line tools. Every
// mistake is a UsageError (exit 64): an unknown option, a repeated one, a value given to a
// flag, a missing value, more positional arguments than the tool takes.
#pragma once
#include <array>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli/tool.hpp"

namespace fmp::host {

class Args {
 public:
  // Parses argv[first..]; `flags` take no value, every other option in `known` takes one;
  // at most `max_positional` arguments that are not options.
  Args(int argc, char** argv, int first, const std::set<std::string>& known,
       const std::set<std::string>& flags = {}, std::size_t max_positional = 0) {
    for (int i = first; i < argc; ++i) {
      std::string a = argv[i];
      if (a.size() > 1 && a[0] == '-' && a.rfind("--", 0) != 0 && !looks_numeric(a))
        throw UsageError("unknown option " + a + " (options are spelled --name)");
      if (a.rfind("--", 0) != 0 || a == "--") {
        if (positional_.size() >= max_positional)
          throw UsageError(max_positional == 0 ? "unexpected argument '" + a + "'"
                                               : "unexpected argument '" + a + "' (at most " +
                                                     std::to_string(max_positional) + " expected)");
        positional_.push_back(a);
        continue;
      }
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (!known.count(name) && !flags.count(name)) throw UsageError("unknown option --" + name);
      if (flags.count(name) && inline_value) throw UsageError("option --" + name + " takes no value");
      if (!flags.count(name) && !inline_value) {
        if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value");
        value = argv[++i];
      }
      if (values_.count(name)) throw UsageError("option --" + name + " given twice");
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
    if (!has(name)) throw UsageError("missing required option --" + name);
    return parse_number(name, str(name));
  }
  long integer(const std::string& name, long fallback, long lo, long hi) const {
    if (!has(name)) return fallback;
    const std::string& s = values_.at(name);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') throw UsageError("--" + name + ": '" + s + "' is not an integer");
    if (v < lo || v > hi)
      throw UsageError("--" + name + ": " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "]");
    return v;
  }
  const std::vector<std::string>& positional() const { return positional_; }

  // --goal-tolerance DY,DXD (evaluate, plan): both within (0, 1], or a UsageError; (0, 0)
  // when the option is absent (exact goals).
  std::array<double, 2> goal_tolerance() const {
    if (!has("goal-tolerance")) return {0.0, 0.0};
    const std::string v = str("goal-tolerance", "");
    const std::size_t comma = v.find(',');
    if (comma == std::string::npos) throw UsageError("--goal-tolerance must be DY,DXD (e.g. 0.005,0.01)");
    const std::array<double, 2> t{parse_number("goal-tolerance", v.substr(0, comma)),
                                  parse_number("goal-tolerance", v.substr(comma + 1))};
    if (!(t[0] > 0 && t[0] <= 1 && t[1] > 0 && t[1] <= 1))
      throw UsageError("--goal-tolerance: both entries must be within (0, 1], got '" + v + "'");
    return t;
  }

  // A finite number, or a UsageError that names the option.
  static double parse_number(const std::string& name, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || v != v || v - v != 0)
      throw UsageError("--" + name + ": '" + s + "' is not a finite number");
    return v;
  }

 private:
  // "-0.5" is a value (e.g. after --alpha), not an option.
  static bool looks_numeric(const std::string& s) {
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0';
  }
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace fmp::host
