// build_tools/blob_object.h — the linkable forms of a blob: a relocatable ELF object and a C
// header, each holding the .bin bytes under ts_blob_<stem>.
#pragma once
#include <string>

namespace tileshade::build {

/// "ts_blob_" + stem with every character that is not [A-Za-z0-9_] replaced by '_'.
std::string blobSymbol(const std::string& stem);

/// An x86-64 ELF relocatable object defining, in .rodata (64-byte aligned),
/// `const unsigned char <symbol>[N]` holding bytes and `const unsigned long long <symbol>_size`
/// = N. Written directly (no compiler run), so it is byte-for-byte deterministic.
std::string makeBlobObject(const std::string& symbol, const std::string& bytes);

/// A C/C++ header with the bytes as `static const unsigned char <symbol>[]` plus
/// `<symbol>_size`, an include guard, and `comment` (already formatted lines) at the top.
std::string makeBlobHeader(const std::string& symbol, const std::string& bytes, const std::string& comment);

}  // namespace tileshade::build
