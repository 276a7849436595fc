// command_line/arguments.cpp — parsing "--name value", "--name=value", "-j N", flags, greedy lists, positionals.
#include "command_line/arguments.h"

#include "command_line/closest_name.h"

#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace tileshade::command_line {

namespace {

const OptionSpec* findLong(const CommandSpec& spec, const std::string& name) {
  for (const OptionSpec& o : spec.options)
    if (o.name == name) return &o;
  return nullptr;
}

const OptionSpec* findShort(const CommandSpec& spec, char c) {
  for (const OptionSpec& o : spec.options)
    if (o.short_name != 0 && o.short_name == c) return &o;
  return nullptr;
}

std::string positionalCount(const CommandSpec& spec) {
  if (spec.min_positionals == spec.max_positionals) return std::to_string(spec.min_positionals);
  return std::to_string(spec.min_positionals) + ".." + std::to_string(spec.max_positionals);
}

}  // namespace

bool Arguments::parse(const CommandSpec& spec, const std::vector<std::string>& argv, std::string* err) {
  const std::string see = " (see '" + spec.program + " " + spec.name + " --help')";
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      return true;
    }
    const OptionSpec* o = nullptr;
    std::string value;
    bool inline_value = false;
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::string name = a.substr(2);
      if (size_t eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      o = findLong(spec, name);
      if (!o) {
        std::vector<std::string> names;
        for (const OptionSpec& known : spec.options) names.push_back(known.name);
        *err = "unknown option --" + name + didYouMean(name, names, "--", "") + see;
        return false;
      }
    } else if (a.size() >= 2 && a[0] == '-' && a[1] != '-' && !(a[1] >= '0' && a[1] <= '9')) {
      o = findShort(spec, a[1]);
      if (!o) {
        *err = "unknown option " + a.substr(0, 2) + see;
        return false;
      }
      if (a.size() > 2) {
        value = a.substr(2);
        inline_value = true;
      }
    } else {
      positionals_.push_back(a);
      continue;
    }
    std::vector<std::string>& slot = values_[o->name];
    if (o->value_name.empty()) {
      if (inline_value) {
        *err = "option --" + o->name + " takes no value";
        return false;
      }
      slot.push_back("1");
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argv.size()) {
        *err = "option --" + o->name + " needs a value (" + o->value_name + ")";
        return false;
      }
      if (argv[i + 1].rfind("--", 0) == 0) {
        *err = "option --" + o->name + " needs a value (" + o->value_name + "), got the option " + argv[i + 1] +
               " (write --" + o->name + "=VALUE for a value starting with --)";
        return false;
      }
      value = argv[++i];
    }
    slot.push_back(value);
    while (o->greedy && i + 1 < argv.size() && !argv[i + 1].empty() && argv[i + 1][0] != '-')
      slot.push_back(argv[++i]);
  }
  const int n = int(positionals_.size());
  if (n < spec.min_positionals || n > spec.max_positionals) {
    if (spec.max_positionals == 0)
      *err = "unexpected argument '" + positionals_.front() + "'" + see;
    else
      *err = "expected " + positionalCount(spec) + " positional argument(s), got " + std::to_string(n) +
             "; usage: " + spec.usage;
    return false;
  }
  return true;
}

std::string Arguments::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> Arguments::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

bool Arguments::getInt(const std::string& name, long long lo, long long hi, long long fallback, long long* out,
                       std::string* err) const {
  if (!has(name)) {
    *out = fallback;
    return true;
  }
  const std::string s = get(name);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    *err = "option --" + name + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got '" + s + "'";
    return false;
  }
  *out = v;
  return true;
}

std::string helpText(const CommandSpec& spec) {
  constexpr size_t kColumn = 30;
  std::ostringstream o;
  o << "usage: " << spec.usage << "\n\n" << spec.summary << "\n\noptions:\n";
  auto line = [&](std::string left, const std::string& help) {
    if (left.size() < kColumn) left.resize(kColumn, ' ');
    else left += "\n" + std::string(kColumn, ' ');
    o << left << help << "\n";
  };
  for (const OptionSpec& opt : spec.options) {
    std::string left = "  ";
    left += opt.short_name ? std::string("-") + opt.short_name + ", " : "    ";
    left += "--" + opt.name + (opt.value_name.empty() ? "" : " " + opt.value_name);
    line(left, opt.help);
  }
  line("  -h, --help", "show this help");
  return o.str();
}

int handleParse(const CommandSpec& spec, Arguments& args, const std::vector<std::string>& argv) {
  std::string err;
  if (!args.parse(spec, argv, &err)) {
    std::cerr << spec.program << " " << spec.name << ": " << err << "\n";
    return 1;
  }
  if (args.wantsHelp()) {
    std::cout << helpText(spec);
    return 0;
  }
  return -1;
}

}  // namespace tileshade::command_line
