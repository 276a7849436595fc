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

/// Creates the missing directories above `path` with mode 0700 (as ssh-keygen makes ~/.ssh), and
/// names each one made in `made`; existing ones are left as they are.
bool makeKeyDirectories(const std::string& path, std::vector<std::string>* made, std::string* err) {
  std::vector<std::string> missing;
  for (std::filesystem::path dir = std::filesystem::path(path).parent_path(); !dir.empty();
       dir = dir.parent_path()) {
    struct stat st;
    if (lstat(dir.c_str(), &st) == 0 || errno != ENOENT) break;  // there (or not ours to make)
    missing.push_back(dir.string());
    if (dir == dir.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (mkdir(it->c_str(), 0700) != 0 && errno != EEXIST) {
      *err = *it + ": " + std::strerror(errno);
      return false;
    }
    made->push_back(*it);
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
  for (const std::string& d : made) std::cout << "created " << d << " (mode 0700)\n";
  const bool ok = createExclusive(key, formatSecretKey(sk), 0600, &err);
  sk.fill(0);
  if (!ok) return fail("keygen", err);
  if (!writeBytesAtomically(pub, formatPublicKey(pk), &err)) {
    unlink(key.c_str());
    return fail("keygen", err);
  }
  std::cout << "wrote " << key << " (secret, keep private) and " << pub << " (public key " << keyId(pk) << ")\n";
  return 0;
}

}  // namespace tileshade::cli
