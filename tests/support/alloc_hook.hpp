// puppetry tests — a counting global allocator for the zero-allocation test (ARCHITECTURE.md:
// "runtime (per frame): no heap allocation after construction"). Include from exactly one TU.
//
// Replaces every form of the global operator new / delete (C++17, incl. aligned and nothrow)
// and, on glibc without AddressSanitizer, also interposes malloc/calloc/realloc/free and the
// aligned C allocators (Eigen's dynamic matrices allocate with std::malloc, not operator new).
// Every allocation increments a counter; allocation_count() reads it. Other files of the same
// executable include "alloc_count.hpp" (the counter alone) instead.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#include "alloc_count.hpp"  // the counter and allocations_during / allocations_per_call

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ALLOC_HOOK_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define ALLOC_HOOK_MALLOC 0
#endif
#endif
#if !defined(ALLOC_HOOK_MALLOC)
#if defined(__GLIBC__) && defined(__linux__)
#define ALLOC_HOOK_MALLOC 1
#else
#define ALLOC_HOOK_MALLOC 0
#endif
#endif

#if ALLOC_HOOK_MALLOC
// glibc's own entry points: the interposed C allocators below forward to them.
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* __libc_memalign(std::size_t, std::size_t) noexcept;
void __libc_free(void*) noexcept;

void* malloc(std::size_t n) noexcept {
  alloc_hook::note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) noexcept {
  alloc_hook::note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) noexcept {
  alloc_hook::note();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t al, std::size_t n) noexcept {
  alloc_hook::note();
  return __libc_memalign(al, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) noexcept {
  alloc_hook::note();
  return __libc_memalign(al, n);
}
int posix_memalign(void** out, std::size_t al, std::size_t n) noexcept {
  alloc_hook::note();
  void* p = __libc_memalign(al, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#define ALLOC_HOOK_RAW_MALLOC(n) __libc_malloc(n)
#define ALLOC_HOOK_RAW_MEMALIGN(al, n) __libc_memalign(al, n)
#define ALLOC_HOOK_RAW_FREE(p) __libc_free(p)
#else
#define ALLOC_HOOK_RAW_MALLOC(n) std::malloc(n)
#define ALLOC_HOOK_RAW_MEMALIGN(al, n) std::aligned_alloc(al, ((n) + (al) - 1) / (al) * (al))
#define ALLOC_HOOK_RAW_FREE(p) std::free(p)
#endif

namespace alloc_hook {
inline void* raw_new(std::size_t n) {
  note();
  if (void* p = ALLOC_HOOK_RAW_MALLOC(n ? n : 1)) return p;
  throw std::bad_alloc();
}
inline void* raw_new_aligned(std::size_t n, std::align_val_t al) {
  note();
  if (void* p = ALLOC_HOOK_RAW_MEMALIGN(static_cast<std::size_t>(al), n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace alloc_hook

void* operator new(std::size_t n) { return alloc_hook::raw_new(n); }
void* operator new[](std::size_t n) { return alloc_hook::raw_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return alloc_hook::raw_new(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return alloc_hook::raw_new(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t al) { return alloc_hook::raw_new_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return alloc_hook::raw_new_aligned(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  try { return alloc_hook::raw_new_aligned(n, al); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  try { return alloc_hook::raw_new_aligned(n, al); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete(void* p, std::size_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p, std::size_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete(void* p, std::align_val_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p, std::align_val_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { ALLOC_HOOK_RAW_FREE(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { ALLOC_HOOK_RAW_FREE(p); }
