// build_tools/key_selection.cpp — keys files, the canonical key space, de-duplication.
#include "build_tools/key_selection.h"

#include <algorithm>

#include "scene/atomic_file.h"

namespace tileshade::build {

bool parseSpecModes(const std::string& spec, std::vector<PermutationKey>* modes, std::string* err) {
  PermutationKey sg;
  sg.set(Feature::SpecSg);
  if (spec == "exact") *modes = {PermutationKey{0}};
  else if (spec == "sg") *modes = {sg};
  else if (spec == "both" || spec.empty()) *modes = {PermutationKey{0}, sg};
  else {
    *err = "unknown --spec '" + spec + "' (exact, sg or both)";
    return false;
  }
  return true;
}

bool parseKeyWord(const std::string& word, std::vector<PermutationKey>* out, std::string* err) {
  PermutationKey sg;
  sg.set(Feature::SpecSg);
  if (word == "uber" || word == "uber-exact" || word == "uber-sg") {
    if (word != "uber-sg") out->push_back(uberKey(PermutationKey{0}));
    if (word != "uber-exact") out->push_back(uberKey(sg));
    return true;
  }
  const auto key = parseKey(word, err);
  if (!key) return false;
  out->push_back(*key);
  return true;
}

bool readKeysFile(const std::string& path, std::vector<PermutationKey>* out, std::string* err) {
  std::string text;
  if (!readFileBytes(path, 16u << 20, &text, err)) {
    *err = "cannot read keys file " + path + " (" + *err + ")";
    return false;
  }
  size_t line_no = 0, start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const size_t b = line.find_first_not_of(" \t"), e_ = line.find_last_not_of(" \t\r");
    std::string e;
    if (!parseKeyWord(line.substr(b, e_ - b + 1), out, &e)) {
      *err = path + ":" + std::to_string(line_no) + ": " + e;
      return false;
    }
  }
  return true;
}

std::vector<PermutationKey> allCanonicalKeys(const std::vector<PermutationKey>& modes) {
  std::vector<uint32_t> bits;
  const uint32_t presence = presenceBits();
  for (PermutationKey mode : modes) {
    // Enumerate the subsets of the presence mask.
    uint32_t s = 0;
    do {
      const PermutationKey k{s | (mode.bits & modeBits())};
      if (isCanonical(k)) bits.push_back(k.bits);
      s = (s - presence) & presence;
    } while (s != 0);
  }
  std::sort(bits.begin(), bits.end());
  bits.erase(std::unique(bits.begin(), bits.end()), bits.end());
  std::vector<PermutationKey> keys;
  for (uint32_t b : bits) keys.push_back(PermutationKey{b});
  return keys;
}

uint64_t keySpaceSize() {
  return (uint64_t(1) << __builtin_popcount(presenceBits())) << __builtin_popcount(modeBits());
}

uint64_t canonicalKeySpaceSize() {
  std::vector<PermutationKey> modes;
  // Every combination of mode bits.
  const uint32_t m = modeBits();
  uint32_t s = 0;
  do {
    modes.push_back(PermutationKey{s});
    s = (s - m) & m;
  } while (s != 0);
  return allCanonicalKeys(modes).size();
}

void addKeys(KeySelection* sel, const std::vector<PermutationKey>& keys) {
  sel->given += keys.size();
  for (PermutationKey k : keys) sel->keys.push_back(canonicalize(k));
}

void finishSelection(KeySelection* sel, const std::vector<PermutationKey>& modes) {
  for (PermutationKey mode : modes) {
    sel->keys.push_back(uberKey(mode));
    ++sel->given;
    ++sel->uber;
  }
  std::sort(sel->keys.begin(), sel->keys.end());
  sel->keys.erase(std::unique(sel->keys.begin(), sel->keys.end()), sel->keys.end());
}

}  // namespace tileshade::build
