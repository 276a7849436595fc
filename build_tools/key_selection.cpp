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

namespace {
// A keys-file line's use count: decimal digits only, 1..kMaxKeyUses.
bool parseUses(const std::string& word, uint64_t* uses, std::string* err) {
  uint64_t v = 0;
  bool ok = !word.empty() && word.size() <= 15;
  for (char c : word) ok &= c >= '0' && c <= '9';
  if (ok)
    for (char c : word) v = v * 10 + uint64_t(c - '0');
  if (!ok || v == 0 || v > kMaxKeyUses) {
    *err = "bad use count '" + word + "' (a whole number from 1 to " + std::to_string(kMaxKeyUses) + ")";
    return false;
  }
  *uses = v;
  return true;
}
}  // namespace

bool readKeysFile(const std::string& path, std::vector<PermutationKey>* out, std::string* err,
                  std::vector<uint64_t>* uses) {
  std::string text;
  if (!readFileBytes(path, 16u << 20, &text, err)) {
    *err = "cannot read keys file " + path + " (" + *err + ")";
    return false;
  }
  if (uses) uses->resize(out->size(), 1);
  size_t line_no = 0, start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> words;
    for (size_t p = line.find_first_not_of(" \t\r"); p != std::string::npos; p = line.find_first_not_of(" \t\r", p)) {
      const size_t q = std::min(line.find_first_of(" \t\r", p), line.size());
      words.push_back(line.substr(p, q - p));
      p = q;
    }
    uint64_t count = 1;
    std::string e;
    if (words.size() > 2)
      e = "expected a key and an optional use count, found a third word '" + words[2] + "'";
    else if (parseKeyWord(words[0], out, &e) && (words.size() < 2 || parseUses(words[1], &count, &e)))
      e.clear();
    if (!e.empty()) {
      *err = path + ":" + std::to_string(line_no) + ": " + e;
      return false;
    }
    if (uses) uses->resize(out->size(), count);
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
