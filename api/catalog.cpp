// api/catalog.cpp — the public Catalog handle over the runtime's validated catalog.
#include "tileshade/catalog.h"

#include "api/catalog_impl.h"
#include "permutations/catalog_crypto.h"
#include "scene/atomic_file.h"

namespace tileshade::api {

namespace {

std::shared_ptr<const Catalog::Impl> wrap(std::shared_ptr<const tileshade::Catalog> catalog) {
  return std::make_shared<const Catalog::Impl>(Catalog::Impl{std::move(catalog)});
}

}  // namespace

Catalog::Catalog() : impl_(wrap(std::make_shared<const tileshade::Catalog>())) {}
Catalog::Catalog(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
Catalog::~Catalog() = default;
Catalog::Catalog(const Catalog&) = default;
Catalog& Catalog::operator=(const Catalog&) = default;

Catalog Catalog::embedded() {
  auto catalog = std::make_shared<tileshade::Catalog>();
  catalog->addEmbedded();
  return Catalog(wrap(std::move(catalog)));
}

bool Catalog::fromDirectory(const std::string& dir, const DirectoryTrust& trust, Catalog* out, std::string* error) {
  CatalogTrust t;
  t.trust_permissions = trust.trust_permissions;
  if (!trust.require_signature_key.empty()) {
    std::string text;
    if (!readFileBytes(trust.require_signature_key, 4096, &text, error)) return false;
    if (!parsePublicKey(text, &t.signer, error)) {
      *error = trust.require_signature_key + ": " + *error;
      return false;
    }
    t.require_signature = true;
  }
  auto catalog = std::make_shared<tileshade::Catalog>();
  if (!catalog->addDirectory(dir, error, t)) return false;
  *out = Catalog(wrap(std::move(catalog)));
  return true;
}

size_t Catalog::blobCount() const { return impl_->catalog->entries().size(); }

std::vector<uint32_t> Catalog::keyBits(const std::string& isa) const {
  std::vector<uint32_t> keys;
  KernelIsa which;
  if (!parseIsa(isa, &which)) return keys;
  for (const CatalogEntry& e : impl_->catalog->entries())
    if (e.info.isa == which) keys.push_back(e.info.key.bits);
  return keys;
}

Catalog publicCatalog(std::shared_ptr<const tileshade::Catalog> catalog) { return Catalog(wrap(std::move(catalog))); }
std::shared_ptr<const tileshade::Catalog> runtimeCatalog(const Catalog& catalog) { return catalog.impl_->catalog; }

std::string Catalog::refusalSummary() const {
  return impl_->catalog->refusals().empty() ? "" : impl_->catalog->refusalSummary();
}

Catalog Catalog::withExecutableUbershaders(Specular specular, std::vector<std::string>* added_isas) const {
  auto catalog = std::make_shared<tileshade::Catalog>(*impl_->catalog);
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular == Specular::SphericalGaussian);
  const std::vector<KernelIsa> added = catalog->addEmbeddedUbershaders(mode);
  if (added_isas) {
    added_isas->clear();
    for (KernelIsa isa : added) added_isas->push_back(isaName(isa));
  }
  return Catalog(wrap(std::move(catalog)));
}

std::vector<std::string> Catalog::refusals() const {
  std::vector<std::string> lines;
  for (const CatalogRefusal& r : impl_->catalog->refusals()) lines.push_back(r.source + ": " + r.reason);
  return lines;
}

}  // namespace tileshade::api
