// build_tools/build_args.cpp — long options (--x V, --x=V), short -j N / -jN, greedy lists.
#include "build_tools/build_args.h"

#include <cstdlib>

namespace tileshade::build {

std::string ParsedArgs::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> ParsedArgs::all(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

bool ParsedArgs::getInt(const std::string& name, long long lo, long long hi, long long fallback, long long* out,
                        std::string* err) const {
  if (!has(name)) {
    *out = fallback;
    return true;
  }
  const std::string v = get(name);
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > hi) {
    *err = "--" + name + " wants an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got '" + v + "'";
    return false;
  }
  *out = x;
  return true;
}

bool parseArgs(const ArgCommand& cmd, const std::vector<std::string>& argv, ParsedArgs* out, std::string* err) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      out->help = true;
      return true;
    }
    const ArgOption* opt = nullptr;
    std::string inline_value;
    bool has_inline = false;
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      const size_t eq = name.find('=');
      if (eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_inline = true;
      }
      for (const ArgOption& o : cmd.options)
        if (o.name == name) opt = &o;
    } else if (a.size() >= 2 && a[0] == '-' && a[1] != '-') {
      for (const ArgOption& o : cmd.options)
        if (o.short_name == a[1]) opt = &o;
      if (opt && a.size() > 2) {
        inline_value = a.substr(2);
        has_inline = true;
      }
    } else if (cmd.positionals) {
      out->positionals_.push_back(a);
      continue;
    } else {
      *err = "unexpected argument '" + a + "' (see --help)";
      return false;
    }
    if (!opt) {
      *err = "unknown option '" + a + "' (see --help)";
      return false;
    }
    std::vector<std::string>& slot = out->values_[opt->name];
    if (opt->value_name.empty()) {
      if (has_inline) {
        *err = "option --" + opt->name + " takes no value";
        return false;
      }
      slot.push_back("1");
      continue;
    }
    if (has_inline) {
      slot.push_back(inline_value);
    } else if (i + 1 < argv.size()) {
      slot.push_back(argv[++i]);
    } else {
      *err = "option --" + opt->name + " needs a value (" + opt->value_name + ")";
      return false;
    }
    while (opt->greedy && i + 1 < argv.size() && !argv[i + 1].empty() && argv[i + 1][0] != '-')
      slot.push_back(argv[++i]);
  }
  return true;
}

std::string argHelp(const ArgCommand& cmd) {
  std::string h = "usage: " + cmd.usage + "\n\n" + cmd.summary + "\n\noptions:\n";
  for (const ArgOption& o : cmd.options) {
    std::string left = "  ";
    if (o.short_name) left += std::string("-") + o.short_name + ", ";
    left += "--" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
    if (left.size() < 30) left.resize(30, ' ');
    else left += "\n" + std::string(30, ' ');
    h += left + o.help + "\n";
  }
  return h;
}

}  // namespace tileshade::build
