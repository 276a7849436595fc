// overlay_runtime/executable_memory.h — code memory that is never writable and executable at the
// same address: one region of physical pages mapped twice, a read-write view for loading and a
// read-execute view for running (W^X without mprotect round trips).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace tileshade {

class ExecutableMemory {
 public:
  ExecutableMemory() = default;
  ~ExecutableMemory();
  ExecutableMemory(const ExecutableMemory&) = delete;
  ExecutableMemory& operator=(const ExecutableMemory&) = delete;

  /// Maps `bytes` (rounded up to pages) as a read-write view and a read-execute view of the same
  /// memfd. Returns false with *err on failure.
  bool create(size_t bytes, std::string* err);
  size_t size() const { return size_; }
  uint8_t* writable() { return write_view_; }         ///< PROT_READ | PROT_WRITE
  const uint8_t* executable() const { return exec_view_; }  ///< PROT_READ | PROT_EXEC
  /// Copies code into the region at `offset` (through the writable view) and makes it safe to
  /// execute through the executable view (a serialising instruction after the stores).
  void load(size_t offset, const uint8_t* code, size_t size);

 private:
  int fd_ = -1;
  size_t size_ = 0;
  uint8_t* write_view_ = nullptr;
  uint8_t* exec_view_ = nullptr;
};

}  // namespace tileshade
