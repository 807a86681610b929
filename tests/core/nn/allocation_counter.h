#pragma once
// Counts heap allocations made by the current thread: a replacing global operator new (what the
// C++ code calls) and, because Eigen allocates with std::malloc rather than new, malloc & co.
// interposed over glibc's (__libc_*). Include in exactly ONE source file of a test executable.

#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace exo::test {

inline thread_local long allocation_count = 0;

/// Counts the allocations of this thread between construction and count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count) {}
  long count() const { return allocation_count - start_; }

 private:
  long start_;
};

}  // namespace exo::test

extern "C" {
void* malloc(std::size_t size) {
  ++exo::test::allocation_count;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++exo::test::allocation_count;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++exo::test::allocation_count;
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++exo::test::allocation_count;
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++exo::test::allocation_count;
  return __libc_memalign(alignment, size);
}
}

void* operator new(std::size_t size) {
  ++exo::test::allocation_count;
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
