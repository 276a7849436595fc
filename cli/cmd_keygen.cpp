// cli/cmd_keygen.cpp — `tileshade keygen --out NAME`: an Ed25519 key pair to sign catalogs
// (NAME.key, private, mode 0600; NAME.pub, the public key `render --require-signature` takes).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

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

}  // namespace

int runKeygen(const Argv& argv) {
  const CommandSpec spec{
      "keygen",
      "tileshade keygen --out NAME",
      "Creates an Ed25519 key pair for signing catalogs: NAME.key (the secret key, mode 0600;\n"
      "`tileshade build --sign NAME.key`) and NAME.pub (the public key; `tileshade render\n"
      "--require-signature NAME.pub` refuses any catalog it did not sign). Never overwrites.",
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
