// scene/atomic_file.h — "no partial output": write to a temporary sibling, rename on success.
#pragma once
#include <functional>
#include <string>

namespace tileshade {

/// Calls write(tmp_path, err) with a unique temporary path in the directory of `path`. If it
/// returns true the temporary is renamed over `path`; otherwise (or on exception) it is removed
/// and false is returned. *err gets "<path>: <problem>" on failure.
bool writeFileAtomically(const std::string& path,
                         const std::function<bool(const std::string& tmp_path, std::string* err)>& write,
                         std::string* err);

/// Writes a whole text/binary buffer atomically.
bool writeBytesAtomically(const std::string& path, const std::string& bytes, std::string* err);

/// Reads a whole file, refusing files larger than max_bytes.
bool readFileBytes(const std::string& path, size_t max_bytes, std::string* out, std::string* err);

}  // namespace tileshade
