// permutations/catalog_crypto.cpp — libsodium behind the trust model's digests and signatures.
#include "permutations/catalog_crypto.h"

#include <sodium.h>

#include <cstring>
#include <mutex>
#include <sstream>

namespace tileshade {

namespace {

constexpr char kSignDomain[] = "tileshade catalog v1\n";
constexpr char kPublicTag[] = "tileshade-ed25519-public";
constexpr char kSecretTag[] = "tileshade-ed25519-secret";
constexpr char kSignatureTag[] = "tileshade-catalog-signature-v1";

/// Splits "TAG HEX" (one line, optional trailing newline) and decodes HEX into out.
bool parseTagged(const std::string& text, const char* tag, uint8_t* out, size_t size, std::string* err) {
  std::istringstream in(text);
  std::string t, hex, extra;
  in >> t >> hex;
  if (t != tag) {
    *err = std::string("not a ") + tag + " file (it must start with '" + tag + "')";
    return false;
  }
  if (in >> extra) {
    *err = "unexpected text after the key";
    return false;
  }
  if (!fromHex(hex, out, size)) {
    *err = "the key is not " + std::to_string(size * 2) + " hex digits";
    return false;
  }
  return true;
}

}  // namespace

bool cryptoReady() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] { ok = sodium_init() >= 0; });
  return ok;
}

Digest blobDigest(const void* data, size_t size) {
  cryptoReady();
  Digest d{};
  crypto_generichash(d.data(), d.size(), static_cast<const unsigned char*>(data), size, nullptr, 0);
  return d;
}

Digest keyedDigest(const MacKey& key, std::initializer_list<std::string_view> parts) {
  cryptoReady();
  crypto_generichash_state st;
  crypto_generichash_init(&st, key.data(), key.size(), 32);
  for (std::string_view p : parts) {
    uint8_t len[8];
    uint64_t n = p.size();
    for (int i = 0; i < 8; ++i) len[i] = uint8_t(n >> (8 * i));
    crypto_generichash_update(&st, len, sizeof len);
    crypto_generichash_update(&st, reinterpret_cast<const unsigned char*>(p.data()), p.size());
  }
  Digest d{};
  crypto_generichash_final(&st, d.data(), d.size());
  return d;
}

bool digestsEqual(const Digest& a, const Digest& b) { return sodium_memcmp(a.data(), b.data(), a.size()) == 0; }

std::string toHex(const uint8_t* data, size_t size) {
  static const char kDigits[] = "0123456789abcdef";
  std::string s(size * 2, '0');
  for (size_t i = 0; i < size; ++i) {
    s[2 * i] = kDigits[data[i] >> 4];
    s[2 * i + 1] = kDigits[data[i] & 15];
  }
  return s;
}

bool fromHex(const std::string& hex, uint8_t* out, size_t size) {
  if (hex.size() != size * 2) return false;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < size; ++i) {
    const int hi = nibble(hex[2 * i]), lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = uint8_t(hi << 4 | lo);
  }
  return true;
}

std::string keyId(const PublicKey& pk) { return toHex(blobDigest(pk.data(), pk.size())).substr(0, 16); }

bool generateSigningKey(PublicKey* pk, SecretKey* sk) {
  return cryptoReady() && crypto_sign_keypair(pk->data(), sk->data()) == 0;
}

Signature signCatalogIndex(const SecretKey& sk, const std::string& index_bytes) {
  cryptoReady();
  const std::string m = kSignDomain + index_bytes;
  Signature sig{};
  crypto_sign_detached(sig.data(), nullptr, reinterpret_cast<const unsigned char*>(m.data()), m.size(), sk.data());
  return sig;
}

bool verifyCatalogIndex(const PublicKey& pk, const std::string& index_bytes, const Signature& sig) {
  if (!cryptoReady()) return false;
  const std::string m = kSignDomain + index_bytes;
  return crypto_sign_verify_detached(sig.data(), reinterpret_cast<const unsigned char*>(m.data()), m.size(),
                                     pk.data()) == 0;
}

std::string formatPublicKey(const PublicKey& pk) { return std::string(kPublicTag) + " " + toHex(pk) + "\n"; }
std::string formatSecretKey(const SecretKey& sk) { return std::string(kSecretTag) + " " + toHex(sk) + "\n"; }

std::string formatSignature(const PublicKey& pk, const Signature& sig) {
  return std::string(kSignatureTag) + "\nkey " + toHex(pk) + "\nsignature " + toHex(sig) + "\n";
}

bool parsePublicKey(const std::string& text, PublicKey* pk, std::string* err) {
  return parseTagged(text, kPublicTag, pk->data(), pk->size(), err);
}

bool parseSecretKey(const std::string& text, SecretKey* sk, std::string* err) {
  if (!parseTagged(text, kSecretTag, sk->data(), sk->size(), err)) return false;
  // The secret key's second half is its public key: check it really derives from the seed.
  unsigned char pk[32], sk2[64];
  cryptoReady();
  crypto_sign_seed_keypair(pk, sk2, sk->data());
  const bool ok = sodium_memcmp(sk2, sk->data(), 64) == 0;
  sodium_memzero(sk2, sizeof sk2);
  if (!ok) *err = "the secret key is damaged (its public half does not match its seed)";
  return ok;
}

bool parseSignature(const std::string& text, PublicKey* signer, Signature* sig, std::string* err) {
  std::istringstream in(text);
  std::string tag, k, khex, s, shex, extra;
  in >> tag >> k >> khex >> s >> shex;
  if (tag != kSignatureTag || k != "key" || s != "signature" || (in >> extra)) {
    *err = std::string("not a catalog signature (expected '") + kSignatureTag + "', 'key HEX', 'signature HEX')";
    return false;
  }
  if (!fromHex(khex, signer->data(), signer->size()) || !fromHex(shex, sig->data(), sig->size())) {
    *err = "malformed key or signature hex";
    return false;
  }
  return true;
}

PublicKey publicKeyOf(const SecretKey& sk) {
  PublicKey pk{};
  crypto_sign_ed25519_sk_to_pk(pk.data(), sk.data());
  return pk;
}

}  // namespace tileshade
