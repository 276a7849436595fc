// build_tools/elf_verifier.h — proves a compiled kernel is a flat position-independent image:
// reads the object and the linked ELF with <elf.h> and refuses anything a blob cannot contain.
#pragma once
#include <cstdint>
#include <string>

namespace tileshade::build {

enum class VerifyFailure : uint8_t {
  None,
  BadElf,             ///< not a 64-bit little-endian x86-64 ELF, or malformed
  UndefinedSymbol,    ///< an external reference (memset, memcpy, expf, ...)
  WritableSection,    ///< .data, .bss, .got ...: kernels must not have writable globals
  Tls,                ///< thread-local storage
  Relocations,        ///< relocation entries left in the image (not position-independent)
  DynamicSection,     ///< .dynamic / PT_DYNAMIC / PT_INTERP left in the image
  MissingEntry,       ///< no entry symbol
  EntryOutsideImage,  ///< the entry symbol is not inside the image's code
  NotAtAddressZero,   ///< the image does not start at address 0
  TooLarge,           ///< larger than the overlay area
};

/// Stable short name of a failure ("undefined-symbol", "writable-section", ...).
const char* verifyFailureName(VerifyFailure f);

struct VerifyReport {
  VerifyFailure failure = VerifyFailure::None;
  std::string reason;          ///< one sentence naming the section or symbol at fault
  uint64_t entry_offset = 0;   ///< image checks only
  uint64_t image_size = 0;     ///< end of the last loadable byte (image checks only)
  int relocation_entries = 0;  ///< counted in the image (must be 0)
  bool ok() const { return failure == VerifyFailure::None; }
};

/// Checks the compiled object (ET_REL): every symbol defined, no writable allocated section,
/// no TLS, and the entry symbol defined.
VerifyReport verifyKernelObject(const std::string& elf, const std::string& entry);

/// Checks the linked image: no relocation entries, no dynamic sections or segments, no
/// writable or TLS section or segment, no undefined symbol, loaded at address 0, the entry
/// symbol inside an executable section, and image size <= max_image_size.
VerifyReport verifyKernelImage(const std::string& elf, const std::string& entry, uint64_t max_image_size);

/// The flat image of a verified linked ELF, exactly as `llvm-objcopy -O binary` writes it: the
/// bytes of every allocated section with contents, at its address, gaps zero-filled, from 0 to
/// the end of the last one. Done in-process (it saves a tool start per blob); a test checks it
/// against llvm-objcopy-19.
bool extractFlatImage(const std::string& elf, std::string* code, std::string* err);

/// The bytes of a defined symbol (st_value/st_size) of a relocatable object, e.g. the blob array
/// of a generated .o. Returns false when absent.
bool readObjectSymbol(const std::string& elf, const std::string& name, std::string* bytes);

/// The .comment section of a relocatable object (the compiler that produced it, e.g. "Debian
/// clang version 19.1.7 (3~deb12u1)"), NUL separators turned into newlines. False when absent.
bool readObjectProducer(const std::string& elf, std::string* producer);

}  // namespace tileshade::build
