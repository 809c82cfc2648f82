#include "core/heap_shift.h"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace qpole {
namespace {

std::atomic<int> g_shift{0};

// Block layout: [malloc'd start ... | offset (size_t) | user block ...]; the
// offset is at least 16, so the header always fits, and a multiple of 16, so
// the user block keeps malloc's 16-byte alignment.
void* Allocate(std::size_t size) noexcept {
  const std::size_t offset = 16 + 16 * static_cast<std::size_t>(g_shift.load() % 4);
  char* raw = static_cast<char*>(std::malloc(size + offset));
  if (raw == nullptr) return nullptr;
  char* user = raw + offset;
  reinterpret_cast<std::size_t*>(user)[-1] = offset;
  return user;
}

void Release(void* p) noexcept {
  if (p == nullptr) return;
  char* user = static_cast<char*>(p);
  std::free(user - reinterpret_cast<std::size_t*>(user)[-1]);
}

void* AllocateOrThrow(std::size_t size) {
  void* p = Allocate(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void SetHeapShift(int shift) { g_shift.store(shift); }

}  // namespace qpole

// Every non-aligned replaceable form, so that no block is freed by a form
// that did not allocate it.
void* operator new(std::size_t n) { return qpole::AllocateOrThrow(n); }
void* operator new[](std::size_t n) { return qpole::AllocateOrThrow(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return qpole::Allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return qpole::Allocate(n); }
void operator delete(void* p) noexcept { qpole::Release(p); }
void operator delete[](void* p) noexcept { qpole::Release(p); }
void operator delete(void* p, std::size_t) noexcept { qpole::Release(p); }
void operator delete[](void* p, std::size_t) noexcept { qpole::Release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { qpole::Release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { qpole::Release(p); }
