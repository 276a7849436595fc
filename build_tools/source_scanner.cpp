// build_tools/source_scanner.cpp — libclang scan of PERM_* macros (the only file that includes libclang headers).
#include "build_tools/source_scanner.h"

#include <clang-c/Index.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "master_shader/kernel_flags.h"
#include "permutations/permutation_key.h"

namespace tileshade {
namespace {

namespace fs = std::filesystem;

std::string take(CXString s) {
  const char* c = clang_getCString(s);
  std::string r = c ? c : "";
  clang_disposeString(s);
  return r;
}

std::string normPath(const std::string& p) {
  if (p.empty()) return p;
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

bool startsWithPerm(const std::string& s) { return s.rfind("PERM_", 0) == 0; }

struct Spelled {
  CXFile file = nullptr;
  unsigned line = 0, column = 0, offset = 0;
};

Spelled spell(CXSourceLocation loc) {
  Spelled s;
  clang_getSpellingLocation(loc, &s.file, &s.line, &s.column, &s.offset);
  return s;
}

using LocKey = std::tuple<std::string, unsigned, unsigned>;

/// State of one scan: the main translation unit plus the files found so far.
class Scanner {
 public:
  Scanner(CXIndex index, CXTranslationUnit tu, std::vector<std::string> include_dirs,
          std::vector<const char*> args)
      : index_(index), tu_(tu), include_dirs_(std::move(include_dirs)), args_(std::move(args)) {}

  void run(const std::string& main_file, ScanResult* out) {
    main_ = normPath(main_file);
    // The include graph as the preprocessor saw it (every file entered).
    clang_getInclusions(tu_, &Scanner::inclusionVisitor, this);
    // Macro expansions/definitions and #include directives recorded in active regions.
    clang_visitChildren(clang_getTranslationUnitCursor(tu_), &Scanner::cursorVisitor, this);
    // Token walk of every project file, active and inactive regions alike.
    std::vector<std::pair<std::string, CXFile>> files(tu_files_.begin(), tu_files_.end());
    for (auto& [path, file] : files) tokenizeFile(tu_, file, path, true);
    while (!pending_.empty()) {  // files only an inactive #include "..." names
      const std::string path = *pending_.begin();
      pending_.erase(pending_.begin());
      scanSecondary(path);
    }
    finish(out);
  }

 private:
  static void inclusionVisitor(CXFile included, CXSourceLocation* stack, unsigned n, CXClientData d) {
    Scanner* self = static_cast<Scanner*>(d);
    const std::string path = normPath(take(clang_getFileName(included)));
    const bool system =
        clang_Location_isInSystemHeader(clang_getLocationForOffset(self->tu_, included, 0)) ||
        self->isSystemPath(path);
    if (system) {
      self->system_files_.insert(path);
      return;
    }
    self->tu_files_.emplace(path, included);
    if (n > 0) {
      const Spelled from = spell(stack[0]);
      if (from.file) self->addEdge(normPath(take(clang_getFileName(from.file))), path);
    }
  }

  static CXChildVisitResult cursorVisitor(CXCursor c, CXCursor, CXClientData d) {
    Scanner* self = static_cast<Scanner*>(d);
    const CXCursorKind kind = clang_getCursorKind(c);
    if (kind != CXCursor_MacroExpansion && kind != CXCursor_MacroDefinition &&
        kind != CXCursor_InclusionDirective)
      return CXChildVisit_Continue;
    const Spelled at = spell(clang_getCursorLocation(c));
    if (!at.file) return CXChildVisit_Continue;  // command line / built-in
    const std::string file = normPath(take(clang_getFileName(at.file)));
    if (!self->tu_files_.count(file)) return CXChildVisit_Continue;  // system header
    if (kind == CXCursor_InclusionDirective) {
      if (CXFile inc = clang_getIncludedFile(c)) {
        const std::string to = normPath(take(clang_getFileName(inc)));
        if (!self->isSystemPath(to) && !self->system_files_.count(to)) self->addEdge(file, to);
      }
      return CXChildVisit_Continue;
    }
    const std::string name = take(clang_getCursorSpelling(c));
    if (!startsWithPerm(name)) return CXChildVisit_Continue;
    MacroUse u{name, file, at.line, at.column, false, true, ""};
    if (kind == CXCursor_MacroDefinition)
      self->defs_.emplace(LocKey{file, at.line, at.column}, u);
    else
      self->uses_.emplace(LocKey{file, at.line, at.column}, u);  // the token walk's entry wins
    return CXChildVisit_Continue;
  }

  void addEdge(const std::string& from, const std::string& to) {
    if (edge_set_.emplace(from, to).second) edges_.emplace_back(from, to);
  }

  bool isSystemPath(const std::string& path) const {
    for (const char* prefix : {"/usr/include/", "/usr/lib/", "/usr/local/include/"})
      if (path.rfind(prefix, 0) == 0) {
        bool under_project = false;
        for (const std::string& dir : include_dirs_)
          if (path.rfind(normPath(dir) + "/", 0) == 0) under_project = true;
        if (!under_project) return true;
      }
    return false;
  }

  /// Offset just past the logical line (backslash continuations joined) that starts at `from`.
  static size_t logicalLineEnd(const char* text, size_t size, size_t from) {
    for (size_t i = from; i < size; ++i)
      if (text[i] == '\n') {
        size_t j = i;
        if (j > from && text[j - 1] == '\r') --j;
        if (j > from && text[j - 1] == '\\') continue;
        return i;
      }
    return size;
  }

  static bool firstOnLine(const char* text, size_t offset) {
    for (size_t i = offset; i > 0; --i) {
      const char ch = text[i - 1];
      if (ch == '\n') return true;
      if (ch != ' ' && ch != '\t') return false;
    }
    return true;
  }

  /// Walks every token of `file` in `tu` (clang_tokenize re-lexes the buffer, skipped regions too).
  void tokenizeFile(CXTranslationUnit tu, CXFile file, const std::string& path, bool in_main_tu) {
    if (!scanned_.insert(path).second) return;
    size_t size = 0;
    const char* text = clang_getFileContents(tu, file, &size);
    if (!text) return;
    std::vector<std::pair<unsigned, unsigned>> skipped;  // [begin, end): from the line of the
                                                         // directive that began skipping to the
                                                         // end of the one that ended it
    if (in_main_tu) {
      CXSourceRangeList* list = clang_getSkippedRanges(tu, file);
      for (unsigned i = 0; list && i < list->count; ++i)
        skipped.emplace_back(spell(clang_getRangeStart(list->ranges[i])).offset,
                             spell(clang_getRangeEnd(list->ranges[i])).offset);
      if (list) clang_disposeSourceRangeList(list);
    }
    const CXSourceRange whole = clang_getRange(clang_getLocationForOffset(tu, file, 0),
                                               clang_getLocationForOffset(tu, file, unsigned(size)));
    CXToken* tokens = nullptr;
    unsigned n = 0;
    clang_tokenize(tu, whole, &tokens, &n);
    std::string directive;        // name of the directive being read, empty outside directives
    size_t directive_end = 0;     // offset where it ends
    bool expect_name = false;     // the next token is the directive's name
    bool expect_defined = false;  // the next identifier is the name a #define/#undef defines
    std::string prev, prev2;      // the two previous token spellings (for defined(X))
    bool directive_active = true;  // the directive's condition was evaluated / it was processed
    int depth = 0, range = -1, range_depth = 0;  // #if nesting; the skipped range we are in
    bool range_from_if = false;  // that range began at a false #if (its #elifs are evaluated)
    auto rangeOf = [&](size_t offset) {
      for (size_t r = 0; r < skipped.size(); ++r)
        if (offset >= skipped[r].first && offset < skipped[r].second) return int(r);
      return -1;
    };
    size_t hash_offset = 0;
    for (unsigned i = 0; i < n; ++i) {
      const CXTokenKind kind = clang_getTokenKind(tokens[i]);
      const Spelled at = spell(clang_getTokenLocation(tu, tokens[i]));
      const std::string spelling = take(clang_getTokenSpelling(tu, tokens[i]));
      if (!directive.empty() && at.offset >= directive_end) {
        directive.clear();
        expect_name = expect_defined = false;
      }
      if (kind == CXToken_Punctuation && spelling == "#" && directive.empty() && !expect_name &&
          firstOnLine(text, at.offset)) {
        expect_name = true;
        directive = "#";
        directive_end = logicalLineEnd(text, size, at.offset);
        hash_offset = at.offset;
        continue;
      }
      if (expect_name) {
        expect_name = false;
        directive = spelling;
        expect_defined = directive == "define" || directive == "undef";
        const bool is_if = directive == "if" || directive == "ifdef" || directive == "ifndef";
        const bool is_elif = directive == "elif" || directive == "elifdef" || directive == "elifndef";
        const int r = in_main_tu ? rangeOf(hash_offset) : -2;
        if (r == -1) {
          directive_active = true;
        } else if (r == -2) {
          directive_active = false;
        } else if (r != range) {  // the directive that began this skipped range
          range = r;
          range_from_if = is_if;
          range_depth = depth + (is_if ? 1 : 0);
          directive_active = is_if;
        } else {  // inside: only a sibling #elif of a false #if chain is still evaluated
          directive_active = is_elif && range_from_if && depth == range_depth;
        }
        if (is_if) ++depth;
        if (directive == "endif") --depth;
        continue;
      }
      if (directive == "include" && kind == CXToken_Literal && spelling.size() > 2 &&
          spelling.front() == '"')
        noteInclude(path, spelling.substr(1, spelling.size() - 2));
      const bool is_name = expect_defined && kind == CXToken_Identifier;
      expect_defined = false;
      const bool after_defined = prev == "defined" || (prev == "(" && prev2 == "defined");
      prev2 = prev;
      prev = spelling;
      if (kind != CXToken_Identifier || !startsWithPerm(spelling)) continue;
      const bool cond = directive == "if" || directive == "ifdef" || directive == "ifndef" ||
                        directive == "elif" || directive == "elifdef" || directive == "elifndef";
      if (directive == "include" || directive == "pragma" || directive == "error" ||
          directive == "warning" || directive == "line")
        continue;  // message text and file names, not macro uses
      const bool active = !directive.empty() ? directive_active : in_main_tu && rangeOf(at.offset) < 0;
      MacroUse u{spelling, path, at.line, at.column, cond, active, ""};
      const LocKey key{path, at.line, at.column};
      if (cond && (after_defined || directive == "ifdef" || directive == "ifndef" ||
                   directive == "elifdef" || directive == "elifndef"))
        defined_tests_[key] = u;
      if (is_name) {
        defs_[key] = u;
        uses_.erase(key);
      } else {
        uses_[key] = u;
      }
    }
    clang_disposeTokens(tu, tokens, n);
  }

  /// An #include "name" seen by the token walk: a file the TU never entered is scanned on its own.
  void noteInclude(const std::string& from, const std::string& name) {
    std::vector<fs::path> candidates{fs::path(from).parent_path() / name};
    for (const std::string& dir : include_dirs_) candidates.push_back(fs::path(dir) / name);
    for (const fs::path& c : candidates) {
      std::error_code ec;
      if (!fs::is_regular_file(c, ec)) continue;
      const std::string path = normPath(c.string());
      addEdge(from, path);
      if (!tu_files_.count(path) && !scanned_.count(path)) pending_.insert(path);
      return;
    }
  }

  void scanSecondary(const std::string& path) {
    secondary_.insert(path);
    CXTranslationUnit tu = nullptr;
    const unsigned opts = CXTranslationUnit_DetailedPreprocessingRecord |
                          CXTranslationUnit_SingleFileParse | CXTranslationUnit_KeepGoing;
    if (clang_parseTranslationUnit2(index_, path.c_str(), args_.data(), int(args_.size()), nullptr, 0,
                                    opts, &tu) != CXError_Success)
      return;
    if (CXFile f = clang_getFile(tu, path.c_str())) tokenizeFile(tu, f, path, false);
    clang_disposeTranslationUnit(tu);
  }

  void finish(ScanResult* out) {
    for (auto& [key, u] : uses_) {
      out->uses.push_back(u);
      if (!findFeatureByMacro(u.macro)) {
        MacroUse bad = u;
        bad.suggestion = nearestFeatureMacro(u.macro);
        out->undeclared.push_back(bad);
      }
    }
    for (auto& [key, u] : defs_) out->definitions.push_back(u);
    for (auto& [key, u] : defined_tests_) out->defined_tests.push_back(u);
    std::set<std::string> used;
    for (const MacroUse& u : out->uses) used.insert(u.macro);
    for (const FeatureInfo& f : featureTable())
      if (f.kind != FeatureKind::Retired && !used.count(f.macro)) out->unused_features.push_back(f.macro);
    for (auto& [path, file] : tu_files_)
      if (path != main_) out->includes.push_back(path);
    for (const std::string& path : secondary_)
      if (path != main_) out->includes.push_back(path);
    std::sort(out->includes.begin(), out->includes.end());
    out->includes.erase(std::unique(out->includes.begin(), out->includes.end()), out->includes.end());
    out->system_includes.assign(system_files_.begin(), system_files_.end());
    out->include_edges.assign(edges_.begin(), edges_.end());
  }

  CXIndex index_;
  CXTranslationUnit tu_;
  std::vector<std::string> include_dirs_;
  std::vector<const char*> args_;
  std::string main_;
  std::map<std::string, CXFile> tu_files_;  // project files the main TU entered
  std::set<std::string> system_files_, scanned_, pending_, secondary_;
  std::set<std::pair<std::string, std::string>> edge_set_;
  std::vector<std::pair<std::string, std::string>> edges_;  // in the order the preprocessor met them
  std::map<LocKey, MacroUse> uses_, defs_, defined_tests_;
};

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearestFeatureMacro(const std::string& macro) {
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const FeatureInfo& f : featureTable()) {
    if (f.kind == FeatureKind::Retired) continue;
    const size_t d = editDistance(macro, f.macro);
    if (d < best_d) best_d = d, best = f.macro;
  }
  const size_t suffix = macro.size() > 5 ? macro.size() - 5 : 0;  // the part after "PERM_"
  return best_d <= std::max<size_t>(1, suffix / 2) ? best : std::string();
}

std::vector<std::string> masterShaderScanArgs() {
  std::vector<std::string> args{"-x", "c"};
  for (const char* f : TILESHADE_KERNEL_FLAGS) args.push_back(f);
  args.push_back("-march=x86-64-v4");
  for (const std::string& d : keyToDefines(PermutationKey{allFeatureBits()})) args.push_back(d);
#ifdef TS_CLANG_RESOURCE_DIR
  std::error_code ec;
  if (fs::is_directory(TS_CLANG_RESOURCE_DIR, ec)) {
    args.push_back("-resource-dir");
    args.push_back(TS_CLANG_RESOURCE_DIR);
  }
#endif
  return args;
}

bool scanMasterShader(const std::string& source_path, const std::vector<std::string>& include_dirs,
                      const std::vector<std::string>& extra_args, ScanResult* out, std::string* err) {
  *out = ScanResult{};
  std::error_code ec;
  if (!fs::is_regular_file(source_path, ec)) {
    *err = "cannot read " + source_path;
    return false;
  }
  std::vector<std::string> strings = masterShaderScanArgs();
  for (const std::string& dir : include_dirs) strings.push_back("-I" + normPath(dir));
  strings.insert(strings.end(), extra_args.begin(), extra_args.end());
  std::vector<const char*> args;
  for (const std::string& s : strings) args.push_back(s.c_str());

  CXIndex index = clang_createIndex(/*excludeDeclarationsFromPCH=*/0, /*displayDiagnostics=*/0);
  CXTranslationUnit tu = nullptr;
  const std::string main_file = normPath(source_path);
  const CXErrorCode rc = clang_parseTranslationUnit2(
      index, main_file.c_str(), args.data(), int(args.size()), nullptr, 0,
      CXTranslationUnit_DetailedPreprocessingRecord | CXTranslationUnit_KeepGoing, &tu);
  if (rc != CXError_Success || !tu) {
    clang_disposeIndex(index);
    *err = "libclang could not parse " + main_file + " (error " + std::to_string(int(rc)) + ")";
    return false;
  }
  for (unsigned i = 0, n = clang_getNumDiagnostics(tu); i < n; ++i) {
    CXDiagnostic d = clang_getDiagnostic(tu, i);
    if (clang_getDiagnosticSeverity(d) >= CXDiagnostic_Error) {
      const Spelled at = spell(clang_getDiagnosticLocation(d));
      const std::string file = at.file ? normPath(take(clang_getFileName(at.file))) : "<command line>";
      out->diagnostics.push_back(file + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                                 ": error: " + take(clang_getDiagnosticSpelling(d)));
    }
    clang_disposeDiagnostic(d);
  }
  std::vector<std::string> dirs;
  for (const std::string& dir : include_dirs) dirs.push_back(normPath(dir));
  Scanner scanner(index, tu, dirs, args);
  scanner.run(main_file, out);
  clang_disposeTranslationUnit(tu);
  clang_disposeIndex(index);
  return true;
}

}  // namespace tileshade
