// Test support: moves heap blocks by a chosen number of 16-byte steps, under
// any allocator.
//
// A test that checks results do not depend on where buffers sit relative to a
// 64-byte boundary must really move them. Allocating junk first does that with
// glibc's malloc but not with a sanitizer's allocator, whose size classes give
// a block of a given size the same alignment every time. Linking heap_shift.cc
// into a test binary replaces the global (non-aligned) operator new and delete
// of that binary: every block gets a header, and while a shift s is set each
// new block starts 16 * (s mod 4) bytes further on, so its address modulo 64
// takes every multiple of 16. Blocks from aligned operator new are untouched.
// For test binaries only.
#ifndef QPOLE_CORE_HEAP_SHIFT_H_
#define QPOLE_CORE_HEAP_SHIFT_H_

namespace qpole {

// Sets the shift for blocks allocated from now on, by any thread.
// REQUIRES: shift >= 0.
void SetHeapShift(int shift);

// Sets a shift for its lifetime, then restores 0.
class ScopedHeapShift {
 public:
  explicit ScopedHeapShift(int shift) { SetHeapShift(shift); }
  ~ScopedHeapShift() { SetHeapShift(0); }
  ScopedHeapShift(const ScopedHeapShift&) = delete;
  ScopedHeapShift& operator=(const ScopedHeapShift&) = delete;
};

}  // namespace qpole

#endif  // QPOLE_CORE_HEAP_SHIFT_H_
