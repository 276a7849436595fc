// build_tools/build_args.h — the command-line parser of the build commands (`build`, `build-one`,
// `build-catalog`), shared by the tileshade CLI and the standalone tileshade-build.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace tileshade::build {

struct ArgOption {
  std::string name;        ///< long name without "--"
  std::string value_name;  ///< empty: a flag
  std::string help;
  char short_name = 0;     ///< e.g. 'j' for -j N / -jN
  bool greedy = false;     ///< also takes the following arguments that do not start with '-'
};

struct ArgCommand {
  std::string name;     ///< e.g. "build"
  std::string usage;
  std::string summary;
  std::vector<ArgOption> options;
  bool positionals = false;
};

class ParsedArgs {
 public:
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  /// Every value given to a repeatable option, in order.
  std::vector<std::string> all(const std::string& name) const;
  bool getInt(const std::string& name, long long lo, long long hi, long long fallback, long long* out,
              std::string* err) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help = false;

 private:
  friend bool parseArgs(const ArgCommand&, const std::vector<std::string>&, ParsedArgs*, std::string*);
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
};

/// Parses argv (after the command name). --help sets help and stops.
bool parseArgs(const ArgCommand& cmd, const std::vector<std::string>& argv, ParsedArgs* out, std::string* err);
std::string argHelp(const ArgCommand& cmd);

}  // namespace tileshade::build
