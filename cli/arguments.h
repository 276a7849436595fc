// cli/arguments.h — a small declarative command-line parser shared by the tileshade commands.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tileshade::cli {

struct OptionSpec {
  std::string name;        ///< without the leading "--"
  std::string value_name;  ///< empty for a boolean flag
  std::string help;
};

struct CommandSpec {
  std::string name;
  std::string usage;    ///< e.g. "tileshade compare A.exr B.exr [--json]"
  std::string summary;  ///< one paragraph
  std::vector<OptionSpec> options;
  int min_positionals = 0;
  int max_positionals = 0;
};

/// The parsed command line of one command.
class Arguments {
 public:
  /// Parses argv (after the command name). On error returns false and sets *err; "--help"
  /// sets wantsHelp() and stops parsing.
  bool parse(const CommandSpec& spec, const std::vector<std::string>& argv, std::string* err);
  bool wantsHelp() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  /// Integer option in [lo, hi]; returns false with *err on a malformed or out-of-range value.
  bool getInt(const std::string& name, long long lo, long long hi, long long fallback,
              long long* out, std::string* err) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

/// Formats the --help text of a command.
std::string helpText(const CommandSpec& spec);

}  // namespace tileshade::cli
