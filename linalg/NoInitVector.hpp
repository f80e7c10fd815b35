#pragma once
// A std::vector whose resize leaves new elements of trivial types uninitialised.
//
// Why: fresh memory costs on its first touch, when the kernel zeroes each page (about 1-2 s per
// GB on this virtual machine, in the thread that touches it). A big array that std::vector
// zero-fills is touched once on one thread by the fill and then written again by the parallel
// loop that computes it; left uninitialised, its pages are first touched by that loop, on every
// thread. Use it only for arrays a loop writes entirely before anything reads them.
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace bdem {

template <class T>
struct NoInitAllocator : std::allocator<T> {
  using std::allocator<T>::allocator;
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U; // default-initialised: no value for trivial types
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using NoInitVector = std::vector<T, NoInitAllocator<T>>;

} // namespace bdem
