// cli/cmd_keygen.cpp — `tileshade keygen --out NAME`: an Ed25519 key pair to sign catalogs
// (NAME.key, private, mode 0600; NAME.pub, the public key `render --require-signature` takes).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "cli/commands.h"
#include "permutations/catalog_crypto.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

namespace {

/// Creates path exclusively (never replacing a file, never through a symlink) with `mode`.
bool createExclusive(const std::string& path, const std::string& text, mode_t mode, std::string* err) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) {
    *err = path + ": " + (errno == EEXIST ? std::string("already exists (keygen never replaces a key)")
                                          : std::string(std::strerror(errno)));
    return false;
  }
  const bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size()) && fsync(fd) == 0;
  const int saved = errno;
  close(fd);
  if (!ok) {
    unlink(path.c_str());
    *err = path + ": " + std::strerror(saved);
  }
  return ok;
}

/// Removes the directories keygen made (innermost first) when it fails after making them; rmdir
/// removes only empty ones, so nothing else is touched.
void removeMadeDirectories(const std::vector<std::string>& made) {
  for (auto it = made.rbegin(); it != made.rend(); ++it) rmdir(it->c_str());
}

/// Creates the missing directories above `path` with mode 0700 (as ssh-keygen makes ~/.ssh), and
/// names each one made in `made`; existing ones are left as they are. A missing part that is '.'
/// or '..' is refused (what it names depends on links the walk cannot see), and so is a directory
/// that appears, made by someone else, between the check and the mkdir.
bool makeKeyDirectories(const std::string& path, std::vector<std::string>* made, std::string* err) {
  std::vector<std::filesystem::path> missing;
  for (std::filesystem::path dir = std::filesystem::path(path).parent_path(); !dir.empty();
       dir = dir.parent_path()) {
    struct stat st;
    if (lstat(dir.c_str(), &st) == 0 || errno != ENOENT) break;  // there (or not ours to make)
    if (dir.filename() == "." || dir.filename() == "..") {
      *err = path + ": will not create the directories of a path through '" + dir.filename().string() +
             "' (name them without it)";
      return false;
    }
    missing.push_back(dir);
    if (dir == dir.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (mkdir(it->c_str(), 0700) != 0) {
      *err = it->string() + ": " +
             (errno == EEXIST ? std::string("appeared while keygen was creating it (not made by keygen: refused)")
                              : std::string(std::strerror(errno)));
      removeMadeDirectories(*made);
      made->clear();
      return false;
    }
    made->push_back(it->string());
  }
  return true;
}

}  // namespace

int runKeygen(const Argv& argv) {
  const CommandSpec spec{
      "keygen",
      "tileshade keygen --out NAME",
      "Creates an Ed25519 key pair for signing catalogs: NAME.key (the secret key, mode 0600;\n"
      "`tileshade build --sign NAME.key`) and NAME.pub (the public key; `tileshade render\n"
      "--require-signature NAME.pub` refuses any catalog it did not sign). Never overwrites.\n"
      "Missing directories above NAME are created with mode 0700.",
      {{"out", "NAME", "path prefix of the two files"}},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (!args.has("out")) return fail("keygen", "--out NAME is required");
  const std::string name = args.get("out");
  PublicKey pk;
  SecretKey sk;
  if (!generateSigningKey(&pk, &sk)) return fail("keygen", "libsodium could not generate a key");
  std::string err;
  const std::string key = name + ".key", pub = name + ".pub";
  if (access(pub.c_str(), F_OK) == 0) return fail("keygen", pub + ": already exists (keygen never replaces a key)");
  std::vector<std::string> made;
  if (!makeKeyDirectories(key, &made, &err)) return fail("keygen", err);
  const bool ok = createExclusive(key, formatSecretKey(sk), 0600, &err);
  sk.fill(0);
  if (!ok) {
    removeMadeDirectories(made);
    return fail("keygen", err);
  }
  if (!writeBytesAtomically(pub, formatPublicKey(pk), &err)) {
    unlink(key.c_str());
    removeMadeDirectories(made);
    return fail("keygen", err);
  }
  for (const std::string& d : made) std::cout << "created " << d << " (mode 0700)\n";
  std::cout << "wrote " << key << " (secret, keep private) and " << pub << " (public key " << keyId(pk) << ")\n";
  return 0;
}

}  // namespace tileshade::cli
