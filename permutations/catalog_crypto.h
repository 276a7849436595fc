// permutations/catalog_crypto.h — the cryptography of the trust model (libsodium): BLAKE2b-256
// blob digests, keyed digests for the content cache, Ed25519 catalog signatures and key files.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

namespace tileshade {

using Digest = std::array<uint8_t, 32>;        ///< BLAKE2b-256
using PublicKey = std::array<uint8_t, 32>;     ///< Ed25519 public key
using SecretKey = std::array<uint8_t, 64>;     ///< Ed25519 secret key (seed + public key)
using Signature = std::array<uint8_t, 64>;     ///< Ed25519 detached signature
using MacKey = std::array<uint8_t, 32>;        ///< key of the keyed BLAKE2b (cache entries)

/// Initialises libsodium once (thread-safe); false only if the library cannot start.
bool cryptoReady();

/// BLAKE2b-256 of bytes.
Digest blobDigest(const void* data, size_t size);
/// Keyed BLAKE2b-256 over several parts, each length-prefixed (so parts cannot be re-split).
Digest keyedDigest(const MacKey& key, std::initializer_list<std::string_view> parts);
/// Constant-time equality.
bool digestsEqual(const Digest& a, const Digest& b);

std::string toHex(const uint8_t* data, size_t size);
template <size_t N>
std::string toHex(const std::array<uint8_t, N>& a) { return toHex(a.data(), N); }
/// Exactly 2*size lowercase or uppercase hex digits; false otherwise.
bool fromHex(const std::string& hex, uint8_t* out, size_t size);

/// Short, stable name of a public key for messages: the first 16 hex digits of its BLAKE2b.
std::string keyId(const PublicKey& pk);

bool generateSigningKey(PublicKey* pk, SecretKey* sk);
/// Signs the exact bytes of a catalog index (domain-separated: "tileshade catalog v1\n" + bytes).
Signature signCatalogIndex(const SecretKey& sk, const std::string& index_bytes);
bool verifyCatalogIndex(const PublicKey& pk, const std::string& index_bytes, const Signature& sig);

// ---- text formats of key and signature files (docs/overlay_runtime.md, "Trust") -------------
std::string formatPublicKey(const PublicKey& pk);   ///< "tileshade-ed25519-public <hex>\n"
std::string formatSecretKey(const SecretKey& sk);   ///< "tileshade-ed25519-secret <hex>\n"
std::string formatSignature(const PublicKey& pk, const Signature& sig);
bool parsePublicKey(const std::string& text, PublicKey* pk, std::string* err);
bool parseSecretKey(const std::string& text, SecretKey* sk, std::string* err);
bool parseSignature(const std::string& text, PublicKey* signer, Signature* sig, std::string* err);
/// The public half of a secret key.
PublicKey publicKeyOf(const SecretKey& sk);

}  // namespace tileshade
