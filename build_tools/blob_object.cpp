// build_tools/blob_object.cpp — writes the blob's ELF object (by hand, with <elf.h>) and header.
#include "build_tools/blob_object.h"

#include <elf.h>

#include <cstring>
#include <vector>

namespace tileshade::build {

std::string blobSymbol(const std::string& stem) {
  std::string s = "ts_blob_" + stem;
  for (char& c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) c = '_';
  return s;
}

namespace {

template <typename T>
void append(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof v);
}
void padTo(std::string* out, size_t align) {
  while (out->size() % align) out->push_back('\0');
}

}  // namespace

std::string makeBlobObject(const std::string& symbol, const std::string& bytes) {
  // .rodata: the bytes, padded to 8, then the 64-bit size.
  std::string rodata = bytes;
  padTo(&rodata, 8);
  const uint64_t size_offset = rodata.size();
  append(&rodata, uint64_t(bytes.size()));

  std::string strtab(1, '\0');
  const uint32_t name_data = uint32_t(strtab.size());
  strtab += symbol + '\0';
  const uint32_t name_size = uint32_t(strtab.size());
  strtab += symbol + "_size" + '\0';

  const char shstr_raw[] = "\0.rodata\0.symtab\0.strtab\0.shstrtab\0.note.GNU-stack\0";
  const std::string shstrtab(shstr_raw, sizeof shstr_raw - 1);
  auto shname = [&shstrtab](const char* n) { return uint32_t(shstrtab.find(std::string(n) + '\0')); };

  std::vector<Elf64_Sym> syms(3);
  std::memset(syms.data(), 0, sizeof(Elf64_Sym) * syms.size());
  syms[1].st_name = name_data;
  syms[1].st_info = ELF64_ST_INFO(STB_GLOBAL, STT_OBJECT);
  syms[1].st_shndx = 1;
  syms[1].st_value = 0;
  syms[1].st_size = bytes.size();
  syms[2].st_name = name_size;
  syms[2].st_info = ELF64_ST_INFO(STB_GLOBAL, STT_OBJECT);
  syms[2].st_shndx = 1;
  syms[2].st_value = size_offset;
  syms[2].st_size = 8;

  std::string out(sizeof(Elf64_Ehdr), '\0');
  padTo(&out, 64);
  const uint64_t rodata_off = out.size();
  out += rodata;
  padTo(&out, 8);
  const uint64_t symtab_off = out.size();
  for (const Elf64_Sym& s : syms) append(&out, s);
  const uint64_t strtab_off = out.size();
  out += strtab;
  const uint64_t shstrtab_off = out.size();
  out += shstrtab;
  padTo(&out, 8);
  const uint64_t shoff = out.size();

  auto section = [](uint32_t name, uint32_t type, uint64_t flags, uint64_t off, uint64_t size, uint32_t link,
                    uint32_t info, uint64_t align, uint64_t entsize) {
    Elf64_Shdr s;
    std::memset(&s, 0, sizeof s);
    s.sh_name = name;
    s.sh_type = type;
    s.sh_flags = flags;
    s.sh_offset = off;
    s.sh_size = size;
    s.sh_link = link;
    s.sh_info = info;
    s.sh_addralign = align;
    s.sh_entsize = entsize;
    return s;
  };
  const Elf64_Shdr shdrs[] = {
      section(0, SHT_NULL, 0, 0, 0, 0, 0, 0, 0),
      section(shname(".rodata"), SHT_PROGBITS, SHF_ALLOC, rodata_off, rodata.size(), 0, 0, 64, 0),
      section(shname(".symtab"), SHT_SYMTAB, 0, symtab_off, syms.size() * sizeof(Elf64_Sym), 3, 1, 8,
              sizeof(Elf64_Sym)),
      section(shname(".strtab"), SHT_STRTAB, 0, strtab_off, strtab.size(), 0, 0, 1, 0),
      section(shname(".shstrtab"), SHT_STRTAB, 0, shstrtab_off, shstrtab.size(), 0, 0, 1, 0),
      section(shname(".note.GNU-stack"), SHT_PROGBITS, 0, shoff, 0, 0, 0, 1, 0),
  };
  for (const Elf64_Shdr& s : shdrs) append(&out, s);

  Elf64_Ehdr eh;
  std::memset(&eh, 0, sizeof eh);
  std::memcpy(eh.e_ident, ELFMAG, SELFMAG);
  eh.e_ident[EI_CLASS] = ELFCLASS64;
  eh.e_ident[EI_DATA] = ELFDATA2LSB;
  eh.e_ident[EI_VERSION] = EV_CURRENT;
  eh.e_ident[EI_OSABI] = ELFOSABI_NONE;
  eh.e_type = ET_REL;
  eh.e_machine = EM_X86_64;
  eh.e_version = EV_CURRENT;
  eh.e_shoff = shoff;
  eh.e_ehsize = sizeof(Elf64_Ehdr);
  eh.e_shentsize = sizeof(Elf64_Shdr);
  eh.e_shnum = uint16_t(sizeof shdrs / sizeof shdrs[0]);
  eh.e_shstrndx = 4;
  std::memcpy(&out[0], &eh, sizeof eh);
  return out;
}

std::string makeBlobHeader(const std::string& symbol, const std::string& bytes, const std::string& comment) {
  std::string guard = symbol + "_H";
  for (char& c : guard)
    if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
  static const char* hex = "0123456789abcdef";
  std::string h = comment + "#ifndef " + guard + "\n#define " + guard + "\n\n";
  h += "static const unsigned char " + symbol + "[" + std::to_string(bytes.size()) + "] = {";
  for (size_t i = 0; i < bytes.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    h += i % 16 == 0 ? "\n  " : " ";
    h += "0x";
    h += hex[c >> 4];
    h += hex[c & 15];
    h += ',';
  }
  h += "\n};\nstatic const unsigned long long " + symbol + "_size = " + std::to_string(bytes.size()) + "ull;\n\n";
  h += "#endif /* " + guard + " */\n";
  return h;
}

}  // namespace tileshade::build
