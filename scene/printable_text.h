// scene/printable_text.h — bytes from an untrusted file made safe for a one-line error message.
#pragma once
#include <string>
#include <string_view>

namespace tileshade {

/// Printable ASCII kept; every other byte (control characters, ESC, DEL, bytes >= 0x80) written
/// as \xNN, so terminal escape sequences in a file's names can never reach the terminal.
std::string printableText(std::string_view s);

}  // namespace tileshade
