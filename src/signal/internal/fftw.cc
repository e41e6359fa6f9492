#include "signal/internal/fftw.h"

#include <fftw3.h>

#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <utility>

#include "common/error.h"

namespace bt::signal::internal {

template <class T>
FftwBuffer<T>::FftwBuffer(std::size_t n) : size_(n) {
  if (n == 0) return;
  data_ = static_cast<T*>(fftw_malloc(n * sizeof(T)));
  if (!data_) throw std::bad_alloc();
  for (std::size_t i = 0; i < n; ++i) new (data_ + i) T();
}

template <class T>
FftwBuffer<T>::~FftwBuffer() {
  if (data_) fftw_free(data_);
}

template <class T>
FftwBuffer<T>& FftwBuffer<T>::operator=(FftwBuffer&& other) noexcept {
  if (this != &other) {
    if (data_) fftw_free(data_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

template class FftwBuffer<double>;
template class FftwBuffer<std::complex<double>>;

namespace {

static_assert(sizeof(std::complex<double>) == sizeof(fftw_complex));

struct PlanDeleter {
  void operator()(fftw_plan_s* p) const { fftw_destroy_plan(p); }
};
using PlanPtr = std::unique_ptr<fftw_plan_s, PlanDeleter>;

enum class Kind { kR2c, kForward, kBackward };

// Bounded so that a stream of records of different lengths cannot grow memory without limit;
// beyond the bound plans are made, used once and destroyed, which gives the same bits.
constexpr std::size_t kMaxCachedPlans = 64;

std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}

std::map<std::pair<Kind, std::size_t>, PlanPtr>& Cache() {
  static std::map<std::pair<Kind, std::size_t>, PlanPtr> cache;
  return cache;
}

PlanPtr MakePlan(Kind kind, std::size_t n) {
  // Planning arrays from fftw_malloc: same alignment as every FftwBuffer used at execution.
  const int len = static_cast<int>(n);
  BT_DEMAND(static_cast<std::size_t>(len) == n);
  fftw_plan p = nullptr;
  if (kind == Kind::kR2c) {
    RealBuffer in(n);
    ComplexBuffer out(n / 2 + 1);
    p = fftw_plan_dft_r2c_1d(len, in.data(), reinterpret_cast<fftw_complex*>(out.data()),
                             FFTW_ESTIMATE);
  } else {
    ComplexBuffer in(n), out(n);
    p = fftw_plan_dft_1d(len, reinterpret_cast<fftw_complex*>(in.data()),
                         reinterpret_cast<fftw_complex*>(out.data()),
                         kind == Kind::kForward ? FFTW_FORWARD : FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  BT_DEMAND(p != nullptr);
  return PlanPtr(p);
}

// Runs `exec` with a plan for (kind, n), cached when there is room.
template <class Exec>
void WithPlan(Kind kind, std::size_t n, Exec&& exec) {
  fftw_plan plan = nullptr;
  PlanPtr once;
  {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    auto& cache = Cache();
    auto it = cache.find({kind, n});
    if (it != cache.end()) {
      plan = it->second.get();
    } else if (cache.size() < kMaxCachedPlans) {
      plan = cache.emplace(std::make_pair(kind, n), MakePlan(kind, n)).first->second.get();
    } else {
      once = MakePlan(kind, n);
      plan = once.get();
    }
  }
  exec(plan);
  if (once) {
    std::lock_guard<std::mutex> lock(PlannerMutex());  // fftw_destroy_plan is not thread-safe.
    once.reset();
  }
}

}  // namespace

void ForwardReal(const RealBuffer& in, std::size_t n, ComplexBuffer& out) {
  BT_DEMAND(n > 0 && in.size() >= n && out.size() >= n / 2 + 1);
  WithPlan(Kind::kR2c, n, [&](fftw_plan p) {
    // r2c out of place leaves the input intact (FFTW manual §4.3.2), so the const_cast is safe.
    fftw_execute_dft_r2c(p, const_cast<double*>(in.data()),
                         reinterpret_cast<fftw_complex*>(out.data()));
  });
}

void ForwardComplex(const ComplexBuffer& in, std::size_t n, ComplexBuffer& out) {
  BT_DEMAND(n > 0 && in.size() >= n && out.size() >= n && in.data() != out.data());
  WithPlan(Kind::kForward, n, [&](fftw_plan p) {
    fftw_execute_dft(p,
                     reinterpret_cast<fftw_complex*>(const_cast<std::complex<double>*>(in.data())),
                     reinterpret_cast<fftw_complex*>(out.data()));
  });
}

void BackwardComplex(const ComplexBuffer& in, std::size_t n, ComplexBuffer& out) {
  BT_DEMAND(n > 0 && in.size() >= n && out.size() >= n && in.data() != out.data());
  WithPlan(Kind::kBackward, n, [&](fftw_plan p) {
    fftw_execute_dft(p,
                     reinterpret_cast<fftw_complex*>(const_cast<std::complex<double>*>(in.data())),
                     reinterpret_cast<fftw_complex*>(out.data()));
  });
}

std::size_t NextFastSize(std::size_t n) {
  if (n <= 1) return 1;
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

}  // namespace bt::signal::internal
