// permutations/trusted_files.h — who may have written the files whose bytes become code: the
// ssh-style ownership and permission checks in front of catalogs, caches and signing keys.
#pragma once
#include <cstddef>
#include <string>

namespace tileshade {

/// What is being checked, for messages and for the option that overrides the check.
struct TrustSubject {
  const char* what;      ///< "catalog directory", "content cache", "secret key"
  const char* override;  ///< "--trust-catalog"; nullptr: no override exists
};

/// A directory may hold code this process runs when it and every ancestor are owned by this user
/// or root and are not writable by group or others (an ancestor with the sticky bit, like /tmp,
/// may be). Symlinks are resolved first and the real path is checked.
/// *real_path (optional) receives the resolved path: open the directory's files through it.
bool checkTrustedDirectory(const std::string& dir, const TrustSubject& subject, std::string* err,
                           std::string* real_path = nullptr);

/// Opens `path` without following a symlink and reads it (at most max_bytes). When
/// check_permissions, the file must be a regular file owned by this user or root and not writable
/// by group or others; `private_file` further requires no group or other access at all (secret keys).
/// The checks are made on the open descriptor (no race between check and read).
bool readTrustedFile(const std::string& path, size_t max_bytes, bool check_permissions, bool private_file,
                     const TrustSubject& subject, std::string* out, std::string* err);

}  // namespace tileshade
