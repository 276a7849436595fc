// overlay_runtime/executable_memory-posix.cpp — memfd_create + two mmap views (Linux).
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cpuid.h>
#include <cstring>

#include "overlay_runtime/executable_memory.h"

#include "permutations/contracts.h"

namespace tileshade {

ExecutableMemory::~ExecutableMemory() {
  if (write_view_) munmap(write_view_, size_);
  if (exec_view_) munmap(exec_view_, size_);
  if (fd_ >= 0) close(fd_);
}

bool ExecutableMemory::create(size_t bytes, std::string* err) {
  const size_t page = size_t(sysconf(_SC_PAGESIZE));
  size_ = (bytes + page - 1) / page * page;
  if (size_ == 0) size_ = page;
  fd_ = memfd_create("tileshade-overlay", MFD_CLOEXEC);
  if (fd_ < 0) {
    *err = std::string("memfd_create failed: ") + std::strerror(errno);
    return false;
  }
  if (ftruncate(fd_, off_t(size_)) != 0) {
    *err = std::string("ftruncate of the overlay memory failed: ") + std::strerror(errno);
    return false;
  }
  void* w = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (w == MAP_FAILED) {
    *err = std::string("mmap (read-write view) failed: ") + std::strerror(errno);
    return false;
  }
  write_view_ = static_cast<uint8_t*>(w);
  void* x = mmap(nullptr, size_, PROT_READ | PROT_EXEC, MAP_SHARED, fd_, 0);
  if (x == MAP_FAILED) {
    *err = std::string("mmap (read-execute view) failed: ") + std::strerror(errno);
    return false;
  }
  exec_view_ = static_cast<uint8_t*>(x);
  // Fault every page in now (fill with int3), so the first loads of a frame do not pay for it.
  std::memset(write_view_, 0xCC, size_);
  return true;
}

void ExecutableMemory::load(size_t offset, const uint8_t* code, size_t size) {
  TS_ASSERT(write_view_ != nullptr && offset <= size_ && size <= size_ - offset);  // once per load: free
  std::memcpy(write_view_ + offset, code, size);
  // The code is written through another linear address than it runs from: order the stores
  // before any instruction fetch from the executable view with a serialising instruction.
  unsigned a, b, c, d;
  __cpuid(0, a, b, c, d);
  (void)a, (void)b, (void)c, (void)d;
}

}  // namespace tileshade
