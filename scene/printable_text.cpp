// scene/printable_text.cpp — \xNN escaping of untrusted bytes for error messages.
#include "scene/printable_text.h"

#include <cstdio>

namespace tileshade {

std::string printableText(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(char(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace tileshade
