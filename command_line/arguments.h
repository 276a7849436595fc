// command_line/arguments.h — the one declarative command-line parser of tileshade (cli/) and
// tileshade-build (cli/build_main.cpp): options, help layout, range checks, the parse-or-exit step.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace tileshade::command_line {

struct OptionSpec {
  std::string name;        ///< long name without the leading "--"
  std::string value_name;  ///< empty for a boolean flag
  std::string help;
  char short_name = 0;     ///< e.g. 'j' for "-j N" and "-jN"; 0 = none
  bool greedy = false;     ///< also takes the following arguments that do not start with '-'
};

struct CommandSpec {
  std::string name;     ///< e.g. "render"
  std::string usage;    ///< e.g. "tileshade compare A.exr B.exr [--json]"
  std::string summary;  ///< one paragraph
  std::vector<OptionSpec> options;
  int min_positionals = 0;
  int max_positionals = 0;
  std::string program = "tileshade";  ///< the executable, for messages ("see 'tileshade render --help'")
};

/// The parsed command line of one command. Every option may be given more than once: get()
/// returns the last value, all() every value in order.
class Arguments {
 public:
  /// Parses argv (after the command name). On error returns false and sets *err; "--help" or
  /// "-h" sets wantsHelp() and stops parsing. A value that starts with "--" is refused ("--out
  /// --help" is a missing value, not a file): write --out=--x for such a value.
  bool parse(const CommandSpec& spec, const std::vector<std::string>& argv, std::string* err);
  bool wantsHelp() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> all(const std::string& name) const;
  /// Integer option in [lo, hi]; returns false with *err on a malformed or out-of-range value.
  bool getInt(const std::string& name, long long lo, long long hi, long long fallback,
              long long* out, std::string* err) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

/// Formats the --help text of a command (one layout for every command of both executables).
std::string helpText(const CommandSpec& spec);

/// The first step of every command of both executables: parses argv; on an error prints
/// "<program> <command>: <error>" to stderr and returns 1, on --help prints helpText() to stdout
/// and returns 0; returns -1 when the command should go on.
int handleParse(const CommandSpec& spec, Arguments& args, const std::vector<std::string>& argv);

}  // namespace tileshade::command_line
