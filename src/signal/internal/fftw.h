// The one wrapper around FFTW (double precision). Nothing outside src/signal/internal/ sees FFTW.
//
// Plans are made with FFTW_ESTIMATE, so the plan (and hence every output bit) depends only on
// the transform size and kind, never on timing. Plans are cached per (kind, size): FFTW's planner
// is not thread-safe, so planning is serialised by a mutex, while execution uses the new-array
// functions, which FFTW documents as thread-safe. Buffers come from fftw_malloc so that they
// have the alignment the cached plans were made for; the cache is therefore result-neutral.
#pragma once

#include <complex>
#include <cstddef>

namespace bt::signal::internal {

/// An fftw_malloc'ed array, value-initialised to zero. Move-only.
template <class T>
class FftwBuffer {
 public:
  FftwBuffer() = default;
  explicit FftwBuffer(std::size_t n);
  ~FftwBuffer();
  FftwBuffer(FftwBuffer&& other) noexcept : data_(other.data_), size_(other.size_) {
    other.data_ = nullptr;
    other.size_ = 0;
  }
  FftwBuffer& operator=(FftwBuffer&& other) noexcept;
  FftwBuffer(const FftwBuffer&) = delete;
  FftwBuffer& operator=(const FftwBuffer&) = delete;

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

using RealBuffer = FftwBuffer<double>;
using ComplexBuffer = FftwBuffer<std::complex<double>>;

/// Unnormalised forward real DFT: out[k] = Σ_n in[n]·e^{−j2πkn/N}, k = 0..N/2.
/// `in` has N samples, `out` at least N/2 + 1. `in` is not modified.
void ForwardReal(const RealBuffer& in, std::size_t n, ComplexBuffer& out);

/// Unnormalised complex DFT of length n, sign −1 (forward) or +1 (backward). Out of place.
void ForwardComplex(const ComplexBuffer& in, std::size_t n, ComplexBuffer& out);
void BackwardComplex(const ComplexBuffer& in, std::size_t n, ComplexBuffer& out);

/// Smallest m >= n of the form 2^a·3^b·5^c (fast FFTW sizes).
std::size_t NextFastSize(std::size_t n);

}  // namespace bt::signal::internal
