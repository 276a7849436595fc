// cli/arguments.cpp — parsing "--name value", "--name=value", flags and positionals.
#include "cli/arguments.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace tileshade::cli {

static const OptionSpec* findOption(const CommandSpec& spec, const std::string& name) {
  for (const OptionSpec& o : spec.options)
    if (o.name == name) return &o;
  return nullptr;
}

bool Arguments::parse(const CommandSpec& spec, const std::vector<std::string>& argv,
                      std::string* err) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      return true;
    }
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::string name = a.substr(2), value;
      bool inline_value = false;
      if (size_t eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const OptionSpec* o = findOption(spec, name);
      if (!o) {
        *err = "unknown option --" + name + " (see 'tileshade " + spec.name + " --help')";
        return false;
      }
      if (o->value_name.empty()) {
        if (inline_value) {
          *err = "option --" + name + " takes no value";
          return false;
        }
        values_[name] = "1";
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argv.size()) {
          *err = "option --" + name + " needs a value (" + o->value_name + ")";
          return false;
        }
        if (argv[i + 1].rfind("--", 0) == 0) {  // "--out --help": a missing value, not a file
          *err = "option --" + name + " needs a value (" + o->value_name + "), got the option " +
                 argv[i + 1] + " (write --" + name + "=VALUE for a value starting with --)";
          return false;
        }
        value = argv[++i];
      }
      values_[name] = value;
      continue;
    }
    positionals_.push_back(a);
  }
  const int n = int(positionals_.size());
  if (n < spec.min_positionals || n > spec.max_positionals) {
    *err = "expected " +
           (spec.min_positionals == spec.max_positionals
                ? std::to_string(spec.min_positionals)
                : std::to_string(spec.min_positionals) + ".." + std::to_string(spec.max_positionals)) +
           " positional argument(s), got " + std::to_string(n) + "; usage: " + spec.usage;
    return false;
  }
  return true;
}

std::string Arguments::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

bool Arguments::getInt(const std::string& name, long long lo, long long hi, long long fallback,
                       long long* out, std::string* err) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    *out = fallback;
    return true;
  }
  const std::string& s = it->second;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    *err = "option --" + name + ": expected an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], got '" + s + "'";
    return false;
  }
  *out = v;
  return true;
}

std::string helpText(const CommandSpec& spec) {
  std::ostringstream o;
  o << "usage: " << spec.usage << "\n\n" << spec.summary << "\n";
  if (!spec.options.empty()) {
    o << "\noptions:\n";
    for (const OptionSpec& opt : spec.options) {
      std::string left = "  --" + opt.name + (opt.value_name.empty() ? "" : " " + opt.value_name);
      if (left.size() < 26) left.resize(26, ' ');
      else left += "\n" + std::string(26, ' ');
      o << left << opt.help << "\n";
    }
  }
  o << "  --help                  show this help\n";
  return o.str();
}

}  // namespace tileshade::cli
