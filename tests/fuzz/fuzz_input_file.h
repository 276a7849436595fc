// tests/fuzz/fuzz_input_file.h — hands a fuzzer input to a path-based reader through a memfd.
#pragma once
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace tileshade::fuzz {

/// One anonymous in-memory file per process, rewritten for every input; path() names it as
/// /proc/self/fd/N so that readers which open by path (OpenEXR, stat, fopen) see exactly the bytes.
class InputFile {
 public:
  InputFile() : fd_(::memfd_create("tileshade-fuzz", 0)) {}
  ~InputFile() { if (fd_ >= 0) ::close(fd_); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's contents; false if the memfd could not be written (the input is skipped).
  bool set(const uint8_t* data, size_t size) {
    if (fd_ < 0 || ::ftruncate(fd_, 0) != 0) return false;
    size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd_, data + done, size - done, off_t(done));
      if (n <= 0) return false;
      done += size_t(n);
    }
    return true;
  }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

}  // namespace tileshade::fuzz
