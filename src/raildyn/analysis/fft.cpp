#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/error.hpp"

#include <fftw3.h>

#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>

namespace raildyn::analysis {

namespace {

enum class Kind { r2c, c2r, c2c_forward, c2c_backward };

/// FFTW-allocated (aligned) buffer.
template <class T>
struct Buffer {
  explicit Buffer(std::size_t n) : p(static_cast<T*>(fftw_malloc(sizeof(T) * (n ? n : 1)))) {
    if (!p) throw std::bad_alloc();
  }
  ~Buffer() { fftw_free(p); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  T* p;
};

/// Cache of plans; planning (not execution) must be serialised in FFTW.
class PlanCache {
 public:
  ~PlanCache() {
    for (auto& [key, plan] : plans_) fftw_destroy_plan(plan);
  }
  fftw_plan get(Kind kind, std::size_t n) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_tuple(kind, n);
    if (auto it = plans_.find(key); it != plans_.end()) return it->second;
    const int ni = static_cast<int>(n);
    Buffer<double> r(n + 2);
    Buffer<fftw_complex> c(n / 2 + 1 > n ? n / 2 + 1 : n);
    fftw_plan plan = nullptr;
    switch (kind) {
      case Kind::r2c: plan = fftw_plan_dft_r2c_1d(ni, r.p, c.p, FFTW_ESTIMATE); break;
      case Kind::c2r: plan = fftw_plan_dft_c2r_1d(ni, c.p, r.p, FFTW_ESTIMATE); break;
      case Kind::c2c_forward: plan = fftw_plan_dft_1d(ni, c.p, c.p, FFTW_FORWARD, FFTW_ESTIMATE); break;
      case Kind::c2c_backward: plan = fftw_plan_dft_1d(ni, c.p, c.p, FFTW_BACKWARD, FFTW_ESTIMATE); break;
    }
    if (!plan) throw std::runtime_error("FFTW could not create a plan");
    plans_.emplace(key, plan);
    return plan;
  }

 private:
  std::mutex mutex_;
  std::map<std::tuple<Kind, std::size_t>, fftw_plan> plans_;
};

PlanCache& plans() {
  static PlanCache cache;
  return cache;
}

}  // namespace

std::vector<Complex> rfft(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n == 0) throw InputError("rfft: empty signal");
  Buffer<double> in(n);
  Buffer<fftw_complex> out(n / 2 + 1);
  std::memcpy(in.p, x.data(), n * sizeof(double));
  fftw_execute_dft_r2c(plans().get(Kind::r2c, n), in.p, out.p);
  std::vector<Complex> bins(n / 2 + 1);
  std::memcpy(static_cast<void*>(bins.data()), out.p, bins.size() * sizeof(fftw_complex));
  return bins;
}

std::vector<double> irfft(std::span<const Complex> bins, std::size_t n) {
  if (n == 0 || bins.size() != n / 2 + 1) throw InputError("irfft: expected n/2 + 1 bins");
  Buffer<fftw_complex> in(bins.size());
  Buffer<double> out(n);
  std::memcpy(static_cast<void*>(in.p), bins.data(), bins.size() * sizeof(fftw_complex));
  fftw_execute_dft_c2r(plans().get(Kind::c2r, n), in.p, out.p);  // destroys `in`
  std::vector<double> x(out.p, out.p + n);
  for (double& v : x) v /= static_cast<double>(n);
  return x;
}

void fft(std::span<Complex> data, bool inverse) {
  const std::size_t n = data.size();
  if (n == 0) return;
  Buffer<fftw_complex> buf(n);
  std::memcpy(static_cast<void*>(buf.p), data.data(), n * sizeof(fftw_complex));
  fftw_execute_dft(plans().get(inverse ? Kind::c2c_backward : Kind::c2c_forward, n), buf.p, buf.p);
  std::memcpy(static_cast<void*>(data.data()), buf.p, n * sizeof(fftw_complex));
}

std::size_t fast_size(std::size_t n) {
  std::size_t best = 1;
  while (best < n) best *= 2;
  for (std::size_t a = 1; a <= best; a *= 2)
    for (std::size_t b = a; b <= best; b *= 3)
      for (std::size_t c = b; c <= best; c *= 5)
        if (c >= n && c < best) best = c;
  return best;
}

}  // namespace raildyn::analysis
