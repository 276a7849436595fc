// build_tools/source_fingerprint.cpp — comments blanked, blank lines dropped, refusals when unsure.
#include "build_tools/source_fingerprint.h"

#include "permutations/content_hash.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Length of the UTF-8 sequence starting at s[i] (1 for ASCII), 0 when invalid.
size_t utf8Length(const std::string& s, size_t i) {
  const auto b = uint8_t(s[i]);
  if (b < 0x80) return 1;
  const size_t n = (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : (b & 0xF8) == 0xF0 ? 4 : 0;
  if (n == 0 || b == 0xC0 || b == 0xC1 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((uint8_t(s[i + k]) & 0xC0) != 0x80) return 0;
  return n;
}

/// At a line start: "#include <", "#include_next <" or "#import <" (blanks allowed): the
/// position of '<', else npos. Its header name is copied verbatim (// inside it is no comment).
size_t headerNameStart(const std::string& s, size_t i) {
  while (i < s.size() && isBlank(s[i])) ++i;
  if (i >= s.size() || s[i] != '#') return std::string::npos;
  ++i;
  while (i < s.size() && isBlank(s[i])) ++i;
  for (const char* word : {"include_next", "include", "import"}) {
    const std::string w = word;
    if (s.compare(i, w.size(), w) != 0) continue;
    size_t j = i + w.size();
    while (j < s.size() && isBlank(s[j])) ++j;
    return j < s.size() && s[j] == '<' ? j : std::string::npos;
  }
  return std::string::npos;
}

/// Drops trailing blanks and whitespace-only lines; false if that would make a new splice.
bool dropBlankLines(const std::string& text, std::string* out) {
  out->clear();
  size_t start = 0;
  bool continued = false;  // the previous kept line ends with a backslash: its successor stays
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    size_t last = end;
    while (last > start && isBlank(text[last - 1])) --last;
    if (last < end && last > start && text[last - 1] == '\\') return false;
    if (last > start || continued) {
      out->append(text, start, last - start);
      out->push_back('\n');
      continued = last > start && text[last - 1] == '\\';
    }
    start = end + 1;
  }
  return true;
}

}  // namespace

bool commentFreeText(const std::string& s, std::string* out) {
  for (const char* refused : {"__LINE__", "__builtin_LINE", "__builtin_COLUMN", "??"})
    if (s.find(refused) != std::string::npos) return false;
  for (size_t at = s.find('\\'); at != std::string::npos; at = s.find('\\', at + 1)) {
    size_t j = at + 1;
    while (j < s.size() && isBlank(s[j])) ++j;
    if (j < s.size() && s[j] == '\n' && j > at + 1) return false;  // backslash, blanks, newline
    // A splice next to '/' or '*' could join or split a comment delimiter.
    if (j == at + 1 && j < s.size() && s[j] == '\n' &&
        ((at > 0 && (s[at - 1] == '/' || s[at - 1] == '*')) ||
         (j + 1 < s.size() && (s[j + 1] == '/' || s[j + 1] == '*'))))
      return false;
  }
  std::string o;
  o.reserve(s.size());
  bool line_start = true, header_line = false;
  size_t line_begin = 0;  // in o
  size_t i = 0;
  while (i < s.size()) {
    if (line_start) {
      line_start = false;
      header_line = false;
      line_begin = o.size();
      const size_t lt = headerNameStart(s, i);
      if (lt != std::string::npos) {
        const size_t gt = s.find_first_of(">\n", lt);
        if (gt == std::string::npos || s[gt] != '>') return false;
        o.append(s, i, gt + 1 - i);
        i = gt + 1;
        header_line = true;
        continue;
      }
    }
    const char c = s[i];
    const bool comment = c == '/' && i + 1 < s.size() && (s[i + 1] == '/' || s[i + 1] == '*');
    if (comment && !header_line) {
      // A comment on a directive line with a '<' that was not read as a header name: refuse.
      const size_t hash = o.find_first_not_of(" \t\r\f\v", line_begin);
      const std::string line = o.substr(line_begin);
      if (hash != std::string::npos && o[hash] == '#' && line.find('<') != std::string::npos &&
          (line.find("include") != std::string::npos || line.find("import") != std::string::npos))
        return false;
    }
    if (comment && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') {
        if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '\n') return false;  // -Wcomment
        const size_t n = utf8Length(s, i);
        if (n == 0) return false;
        o.append(n, ' ');
        i += n;
      }
      continue;
    }
    if (comment) {
      o.append("  ");
      i += 2;
      for (;;) {
        if (i + 1 >= s.size()) return false;  // unterminated
        if (s[i] == '*' && s[i + 1] == '/') break;
        if (s[i] == '/' && s[i + 1] == '*') return false;  // -Wcomment
        const size_t n = utf8Length(s, i);
        if (n == 0) return false;
        o.append(s[i] == '\n' ? std::string("\n") : std::string(n, ' '));
        i += n;
      }
      o.append("  ");
      i += 2;
      continue;
    }
    if (c == '"' || c == '\'') {
      size_t j = i + 1;
      while (j < s.size() && s[j] != c) {
        if (s[j] == '\n') return false;  // unterminated literal
        j += s[j] == '\\' ? 2 : 1;
      }
      if (j >= s.size()) return false;
      o.append(s, i, j + 1 - i);
      i = j + 1;
      continue;
    }
    o.push_back(c);
    if (c == '\n' && !(i > 0 && s[i - 1] == '\\')) line_start = true;
    ++i;
  }
  return dropBlankLines(o, out);
}

bool sourceFingerprint(const std::vector<std::string>& files, uint64_t* fingerprint,
                       const std::vector<std::string>* names) {
  ContentHash h;
  h.add("tileshade source fingerprint 1");
  for (size_t i = 0; i < files.size(); ++i) {
    std::string bytes, text, err;
    if (!readFileBytes(files[i], 64u << 20, &bytes, &err) || !commentFreeText(bytes, &text)) return false;
    h.add(names ? (*names)[i] : files[i]).add(text);
  }
  *fingerprint = h.value();
  return true;
}

}  // namespace tileshade::build
