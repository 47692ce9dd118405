// Large uninitialized buffers for the plane sweep's volumes (tens to hundreds of MiB),
// 2 MiB aligned and advised as transparent huge pages where the kernel allows it: one page
// fault per 2 MiB instead of per 4 KiB when the volume is first written.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace twoview {

struct FreeDeleter {
  void operator()(void* p) const { std::free(p); }
};
template <typename T>
using VolumeBuffer = std::unique_ptr<T[], FreeDeleter>;

template <typename T>
VolumeBuffer<T> AllocateVolume(size_t count) {
  constexpr size_t kHuge = size_t{2} << 20;
  const size_t bytes = (count * sizeof(T) + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, bytes > 0 ? bytes : kHuge);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: ignored where huge pages are off
#endif
  return VolumeBuffer<T>(static_cast<T*>(p));
}

// A volume buffer kept across calls (the estimator's workspace): grows when a larger volume
// is asked for, else hands out the same memory, which is then already paged in.
class ReusableBuffer {
 public:
  template <typename T>
  T* Get(size_t count) {
    const size_t bytes = count * sizeof(T);
    if (bytes > bytes_) {
      data_.reset();
      data_ = AllocateVolume<uint8_t>(bytes);
      bytes_ = bytes;
    }
    return reinterpret_cast<T*>(data_.get());
  }
  size_t Bytes() const { return bytes_; }

 private:
  VolumeBuffer<uint8_t> data_;
  size_t bytes_ = 0;
};

}  // namespace twoview
