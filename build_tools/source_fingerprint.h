// build_tools/source_fingerprint.h — a hash of C sources that ignores what cannot change a
// compile: comments and blank lines. Two include graphs with the same fingerprint give every
// key the same blob bytes and the same diagnostics, so `watch` answers a comment-only edit with
// "0 compiles" at once, without preprocessing each key.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tileshade::build {

/// The text with every comment byte replaced by a space (newlines inside block comments kept,
/// so every token keeps its line and column, which -Wmisleading-indentation reads), trailing
/// blanks and whitespace-only lines dropped (line numbers only matter through __LINE__, which
/// is refused below). Returns false when the text cannot be judged safely: __LINE__ or
/// __builtin_LINE/__builtin_COLUMN anywhere, trigraphs ("??"), a comment that -Wcomment would
/// warn about ("/*" inside a block comment, a // comment continued by a backslash), a
/// backslash followed by blanks before the newline, invalid UTF-8 in a comment, a comment
/// inside an #include <...> name, or an unterminated comment or literal.
bool commentFreeText(const std::string& text, std::string* out);

/// The fingerprint of these files (path and comment-free text of each; names: the paths to hash
/// instead, e.g. the originals of a snapshot). False when a file cannot be read or judged
/// (commentFreeText): the caller then takes the full path.
bool sourceFingerprint(const std::vector<std::string>& files, uint64_t* fingerprint,
                       const std::vector<std::string>* names = nullptr);

}  // namespace tileshade::build
