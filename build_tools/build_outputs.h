// build_tools/build_outputs.h — the extra outputs of a build: compile_commands.json for clangd,
// and the embedding of blobs into an executable (a generated embeddedBlobs() table + an archive
// of the blob objects), used by tileshade_add_permutations().
#pragma once
#include <string>
#include <vector>

#include "build_tools/blob_compiler.h"
#include "build_tools/build_record.h"

namespace tileshade::build {

struct CompileCommandsInput {
  Toolchain toolchain;
  std::string source, include_dir, out_dir;
  std::vector<PermutationKey> keys;
  std::vector<KernelIsa> isas;
};

/// Writes <out>/compile_commands.json: one entry per (key, ISA), the exact compile (without a
/// launcher) so clangd sees the megashader with that permutation's defines.
bool writeCompileCommands(const CompileCommandsInput& in, std::string* err);

/// The C++ source defining tileshade::embeddedBlobs() over the records' ts_blob_* symbols.
std::string embeddedCatalogSource(const std::vector<BlobRecord>& records);

/// Writes cpp_path (embeddedCatalogSource) and archive_path (llvm-ar of every <stem>.o),
/// each atomically. Fails when there is no record.
bool writeEmbedding(const std::string& out_dir, const std::vector<BlobRecord>& records, const std::string& cpp_path,
                    const std::string& archive_path, std::string* err);

}  // namespace tileshade::build
