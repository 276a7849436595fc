// build_tools/elf_verifier.cpp — the blob verifier: ELF64 section, segment and symbol checks.
#include "build_tools/elf_verifier.h"

#include <elf.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace tileshade::build {

namespace {

/// A bounds-checked view of an ELF64 file.
class ElfView {
 public:
  explicit ElfView(const std::string& bytes) : b_(bytes) {}

  bool open(uint16_t want_type_a, uint16_t want_type_b, std::string* why) {
    if (b_.size() < sizeof(Elf64_Ehdr) || std::memcmp(b_.data(), ELFMAG, SELFMAG) != 0)
      return fail(why, "not an ELF file");
    std::memcpy(&eh_, b_.data(), sizeof eh_);
    if (eh_.e_ident[EI_CLASS] != ELFCLASS64 || eh_.e_ident[EI_DATA] != ELFDATA2LSB || eh_.e_machine != EM_X86_64)
      return fail(why, "not a 64-bit little-endian x86-64 ELF");
    if (eh_.e_type != want_type_a && eh_.e_type != want_type_b) return fail(why, "unexpected ELF type");
    if (eh_.e_shentsize != sizeof(Elf64_Shdr) || !inFile(eh_.e_shoff, uint64_t(eh_.e_shnum) * sizeof(Elf64_Shdr)))
      return fail(why, "section headers outside the file");
    if (eh_.e_phnum && (eh_.e_phentsize != sizeof(Elf64_Phdr) ||
                        !inFile(eh_.e_phoff, uint64_t(eh_.e_phnum) * sizeof(Elf64_Phdr))))
      return fail(why, "program headers outside the file");
    for (int i = 0; i < eh_.e_shnum; ++i) {
      Elf64_Shdr s;
      std::memcpy(&s, b_.data() + eh_.e_shoff + size_t(i) * sizeof s, sizeof s);
      if (s.sh_type != SHT_NOBITS && s.sh_type != SHT_NULL && !inFile(s.sh_offset, s.sh_size))
        return fail(why, "section " + std::to_string(i) + " outside the file");
      sh_.push_back(s);
    }
    for (int i = 0; i < eh_.e_phnum; ++i) {
      Elf64_Phdr p;
      std::memcpy(&p, b_.data() + eh_.e_phoff + size_t(i) * sizeof p, sizeof p);
      ph_.push_back(p);
    }
    if (eh_.e_shstrndx >= sh_.size()) return fail(why, "no section name table");
    return true;
  }

  const std::vector<Elf64_Shdr>& sections() const { return sh_; }
  const std::vector<Elf64_Phdr>& segments() const { return ph_; }
  std::string sectionName(const Elf64_Shdr& s) const { return str(sh_[eh_.e_shstrndx], s.sh_name); }

  /// Calls f(symbol, name) for every symbol of every SHT_SYMTAB section but the null one.
  template <typename F>
  void forEachSymbol(F f) const {
    for (const Elf64_Shdr& s : sh_) {
      if (s.sh_type != SHT_SYMTAB || s.sh_entsize != sizeof(Elf64_Sym) || s.sh_link >= sh_.size()) continue;
      for (uint64_t i = 1; i < s.sh_size / sizeof(Elf64_Sym); ++i) {
        Elf64_Sym sym;
        std::memcpy(&sym, b_.data() + s.sh_offset + i * sizeof sym, sizeof sym);
        f(sym, str(sh_[s.sh_link], sym.st_name));
      }
    }
  }
  const char* data() const { return b_.data(); }

 private:
  bool inFile(uint64_t off, uint64_t size) const { return off <= b_.size() && size <= b_.size() - off; }
  static bool fail(std::string* why, const std::string& w) {
    *why = w;
    return false;
  }
  std::string str(const Elf64_Shdr& table, uint32_t at) const {
    if (table.sh_type != SHT_STRTAB || at >= table.sh_size) return "";
    const char* p = b_.data() + table.sh_offset + at;
    return std::string(p, strnlen(p, table.sh_size - at));
  }

  const std::string& b_;
  Elf64_Ehdr eh_{};
  std::vector<Elf64_Shdr> sh_;
  std::vector<Elf64_Phdr> ph_;
};

VerifyReport failed(VerifyFailure f, const std::string& reason) {
  VerifyReport r;
  r.failure = f;
  r.reason = reason;
  return r;
}

/// Checks shared by the object and the image. Returns a failing report or None.
VerifyReport checkSectionsAndSymbols(const ElfView& elf, const std::string& entry, bool* entry_found,
                                     Elf64_Sym* entry_sym) {
  for (const Elf64_Shdr& s : elf.sections()) {
    const std::string name = elf.sectionName(s);
    if (s.sh_flags & SHF_TLS)
      return failed(VerifyFailure::Tls, "thread-local section " + name + " (kernels cannot use TLS)");
    if ((s.sh_flags & SHF_ALLOC) && (s.sh_flags & SHF_WRITE))
      return failed(VerifyFailure::WritableSection,
                    "writable section " + name + " (" + std::to_string(s.sh_size) +
                        " bytes): kernels must not have writable globals or static data");
  }
  VerifyReport bad;
  elf.forEachSymbol([&](const Elf64_Sym& sym, const std::string& name) {
    if (!bad.ok()) return;
    if (ELF64_ST_TYPE(sym.st_info) == STT_TLS) {
      bad = failed(VerifyFailure::Tls, "thread-local symbol '" + name + "'");
    } else if (sym.st_shndx == SHN_UNDEF && !name.empty()) {
      bad = failed(VerifyFailure::UndefinedSymbol,
                   "undefined symbol '" + name + "': a blob cannot call libc or libm (clang emits memset/"
                   "memcpy for large zero-initialised or copied locals; expf etc. come from libm)");
    } else if (name == entry && sym.st_shndx != SHN_UNDEF) {
      *entry_found = true;
      *entry_sym = sym;
    }
  });
  return bad;
}

}  // namespace

const char* verifyFailureName(VerifyFailure f) {
  switch (f) {
    case VerifyFailure::None: return "ok";
    case VerifyFailure::BadElf: return "bad-elf";
    case VerifyFailure::UndefinedSymbol: return "undefined-symbol";
    case VerifyFailure::WritableSection: return "writable-section";
    case VerifyFailure::Tls: return "tls";
    case VerifyFailure::Relocations: return "relocations";
    case VerifyFailure::DynamicSection: return "dynamic-section";
    case VerifyFailure::MissingEntry: return "missing-entry";
    case VerifyFailure::EntryOutsideImage: return "entry-outside-image";
    case VerifyFailure::NotAtAddressZero: return "not-at-address-zero";
    case VerifyFailure::TooLarge: return "too-large";
  }
  return "unknown";
}

VerifyReport verifyKernelObject(const std::string& bytes, const std::string& entry) {
  ElfView elf(bytes);
  std::string why;
  if (!elf.open(ET_REL, ET_REL, &why)) return failed(VerifyFailure::BadElf, "object: " + why);
  bool found = false;
  Elf64_Sym sym{};
  VerifyReport r = checkSectionsAndSymbols(elf, entry, &found, &sym);
  if (!r.ok()) return r;
  if (!found) return failed(VerifyFailure::MissingEntry, "the entry symbol '" + entry + "' is not defined");
  return r;
}

VerifyReport verifyKernelImage(const std::string& bytes, const std::string& entry, uint64_t max_image_size) {
  ElfView elf(bytes);
  std::string why;
  if (!elf.open(ET_DYN, ET_EXEC, &why)) return failed(VerifyFailure::BadElf, "image: " + why);
  VerifyReport r;
  for (const Elf64_Shdr& s : elf.sections()) {
    const std::string name = elf.sectionName(s);
    if ((s.sh_type == SHT_RELA || s.sh_type == SHT_REL) && s.sh_size > 0) {
      r.relocation_entries += int(s.sh_size / (s.sh_entsize ? s.sh_entsize : sizeof(Elf64_Rela)));
      return failed(VerifyFailure::Relocations,
                    "relocation section " + name + " with " + std::to_string(r.relocation_entries) +
                        " entries: the code is not position-independent (an absolute address in a table "
                        "or a pointer in initialised data)");
    }
    if (s.sh_type == SHT_DYNAMIC || s.sh_type == SHT_DYNSYM || name == ".interp")
      return failed(VerifyFailure::DynamicSection, "dynamic-linking section " + name + " in the image");
  }
  uint64_t lowest = UINT64_MAX, end = 0;
  for (const Elf64_Phdr& p : elf.segments()) {
    if (p.p_type == PT_TLS) return failed(VerifyFailure::Tls, "TLS segment (PT_TLS) in the image");
    if (p.p_type == PT_DYNAMIC || p.p_type == PT_INTERP)
      return failed(VerifyFailure::DynamicSection, "dynamic-linking segment in the image");
    if (p.p_type != PT_LOAD || p.p_memsz == 0) continue;
    if (p.p_flags & PF_W)
      return failed(VerifyFailure::WritableSection, "writable segment at offset " + std::to_string(p.p_vaddr) +
                                                        " (kernels must not have writable data)");
    lowest = std::min<uint64_t>(lowest, p.p_vaddr);
    end = std::max<uint64_t>(end, p.p_vaddr + p.p_memsz);
  }
  if (end == 0) return failed(VerifyFailure::BadElf, "image has no loadable bytes");
  if (lowest != 0)
    return failed(VerifyFailure::NotAtAddressZero, "image starts at " + std::to_string(lowest) + ", not 0");
  bool found = false;
  Elf64_Sym sym{};
  VerifyReport s = checkSectionsAndSymbols(elf, entry, &found, &sym);
  if (!s.ok()) return s;
  if (!found) return failed(VerifyFailure::MissingEntry, "the entry symbol '" + entry + "' is not in the image");
  bool in_code = false;
  for (const Elf64_Shdr& sec : elf.sections())
    if ((sec.sh_flags & SHF_EXECINSTR) && sym.st_value >= sec.sh_addr && sym.st_value < sec.sh_addr + sec.sh_size)
      in_code = true;
  if (!in_code || sym.st_value >= end)
    return failed(VerifyFailure::EntryOutsideImage, "the entry symbol '" + entry + "' at " +
                                                        std::to_string(sym.st_value) + " is outside the image's code");
  r.entry_offset = sym.st_value;
  r.image_size = end;
  if (end > max_image_size) {
    r.failure = VerifyFailure::TooLarge;
    r.reason = "image of " + std::to_string(end) + " bytes is larger than the overlay area (" +
               std::to_string(max_image_size) + " bytes)";
  }
  return r;
}

bool extractFlatImage(const std::string& bytes, std::string* code, std::string* err) {
  ElfView elf(bytes);
  if (!elf.open(ET_DYN, ET_EXEC, err)) return false;
  uint64_t end = 0;
  for (const Elf64_Shdr& s : elf.sections())
    if ((s.sh_flags & SHF_ALLOC) && s.sh_type != SHT_NOBITS && s.sh_size > 0)
      end = std::max<uint64_t>(end, s.sh_addr + s.sh_size);
  if (end == 0 || end > (64u << 20)) {
    *err = "image: no loadable bytes, or implausibly large";
    return false;
  }
  code->assign(end, '\0');
  for (const Elf64_Shdr& s : elf.sections())
    if ((s.sh_flags & SHF_ALLOC) && s.sh_type != SHT_NOBITS && s.sh_size > 0)
      std::memcpy(&(*code)[s.sh_addr], elf.data() + s.sh_offset, s.sh_size);
  return true;
}

bool readObjectSymbol(const std::string& bytes, const std::string& name, std::string* out) {
  ElfView elf(bytes);
  std::string why;
  if (!elf.open(ET_REL, ET_REL, &why)) return false;
  bool found = false;
  elf.forEachSymbol([&](const Elf64_Sym& sym, const std::string& n) {
    if (found || n != name || sym.st_shndx == SHN_UNDEF || sym.st_shndx >= elf.sections().size()) return;
    const Elf64_Shdr& s = elf.sections()[sym.st_shndx];
    if (s.sh_type == SHT_NOBITS || sym.st_value > s.sh_size || sym.st_size > s.sh_size - sym.st_value) return;
    *out = std::string(elf.data() + s.sh_offset + sym.st_value, sym.st_size);
    found = true;
  });
  return found;
}

bool readObjectProducer(const std::string& bytes, std::string* producer) {
  ElfView elf(bytes);
  std::string why;
  if (!elf.open(ET_REL, ET_REL, &why)) return false;
  for (const Elf64_Shdr& s : elf.sections()) {
    if (s.sh_type != SHT_PROGBITS || elf.sectionName(s) != ".comment") continue;
    // NUL-separated strings (one per producer); a clang object has one.
    std::string text(elf.data() + s.sh_offset, s.sh_size);
    for (char& c : text)
      if (c == '\0') c = '\n';
    while (!text.empty() && (text.front() == '\n')) text.erase(text.begin());
    while (!text.empty() && (text.back() == '\n')) text.pop_back();
    *producer = text;
    return true;
  }
  return false;
}

}  // namespace tileshade::build
