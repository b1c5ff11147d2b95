/// \file particles.hpp
/// Structure-of-arrays particle storage.
///
/// Hot fields, read and written inside the neighbour loops (positions,
/// velocities, density, pressure, mass, rates), are separate columns of
/// doubles; the cold field (global id) is kept apart. Every carried column
/// (a particle's state, [0, kNumCarried)) is permuted through one permutation
/// (permute()), so nothing else keeps its own copy of the particle order.
/// The step-local columns after them ([kNumCarried, kNumColumns): the
/// regularisation pass's results) are written and read within one step, after
/// the step's sort: they are neither permuted nor sent with a particle, and
/// a scheme allocates only those it uses (use_step_local()), so the paper's
/// schemes, which use none, pay nothing for them.
///
/// Owned and halo particles: indices [0, owned()) are the particles this
/// process integrates; [owned(), size()) are read-only copies of neighbours'
/// particles (empty in a single-process run).
#pragma once

#include <array>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "core/particles/threading.hpp"

namespace reefsph {

template <int D>
class ParticleSet {
 public:
  /// Named columns. Vector fields occupy D consecutive columns.
  enum Column : int {
    kX = 0,                 // position, m
    kV = kX + D,            // velocity, m/s
    kAcc = kV + D,          // acceleration, m/s^2 (derived each step)
    kVHalf = kAcc + D,      // leap-frog half-step velocity, m/s
    kRho = kVHalf + D,      // density, kg/m^3
    kP,                     // pressure, Pa
    kM,                     // mass, kg (per unit depth in 2D)
    kDrho,                  // density rate, kg/m^3/s (derived each step)
    kRhoHalf,               // leap-frog half-step density, kg/m^3
    kWork,                  // scratch for passes that must not overwrite inputs
    kGradRho,               // renormalised density gradient, kg/m^4 (delta-SPH diffusion; step-local)
    kShift = kGradRho + D,  // particle shift of this step, m (step-local)
    kCorr = kShift + D,     // corrected-gradient matrix L (xx, xy, yy in 2D; step-local)
    kNumColumns = kCorr + D * (D + 1) / 2,
    kNumCarried = kGradRho  // columns [0, kNumCarried) are a particle's state
  };

  /// Which step-local columns a scheme uses: the density gradient and the
  /// shift (particle regularisation), the corrected-gradient matrix (the
  /// gradient correction). The others are kept empty, so a scheme pays no
  /// memory for them (their spans are then empty: a pass must not touch
  /// them). Every column is in use until this is called.
  void use_step_local(bool regularisation, bool correction) {
    for (int c = kGradRho; c < kShift + D; ++c) in_use_[c] = regularisation;
    for (int c = kCorr; c < kNumColumns; ++c) in_use_[c] = correction;
    for (int c = kNumCarried; c < kNumColumns; ++c) {
      if (in_use_[c]) {
        cols_[c].reserve(id_.capacity());
        cols_[c].resize(size(), 0.0);
      } else {
        std::vector<double>().swap(cols_[c]);
      }
    }
  }
  /// Columns of doubles allocated per particle slot.
  int columns_in_use() const {
    int n = 0;
    for (bool u : in_use_) n += u ? 1 : 0;
    return n;
  }

  /// Reserve room for n particles (owned + halo); no allocation happens
  /// afterwards unless size() exceeds it.
  void reserve(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) cols_[c].reserve(n);
    id_.reserve(n);
    scratch_.reserve(n);
    scratch_id_.reserve(n);
  }
  void resize(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) cols_[c].resize(n, 0.0);
    id_.resize(n, 0);
    scratch_.resize(n);
    scratch_id_.resize(n);
    if (owned_ > n) owned_ = n;
  }
  std::size_t size() const { return id_.size(); }
  std::size_t capacity() const { return id_.capacity(); }
  std::size_t owned() const { return owned_; }
  void set_owned(std::size_t n) {
    assert(n <= size());
    owned_ = n;
  }

  std::span<double> col(int c) { return cols_[c]; }
  std::span<const double> col(int c) const { return cols_[c]; }
  double* data(int c) { return cols_[c].data(); }
  const double* data(int c) const { return cols_[c].data(); }

  std::span<double> x(int d) { return col(kX + d); }
  std::span<const double> x(int d) const { return col(kX + d); }
  std::span<double> v(int d) { return col(kV + d); }
  std::span<const double> v(int d) const { return col(kV + d); }
  std::span<double> acc(int d) { return col(kAcc + d); }
  std::span<const double> acc(int d) const { return col(kAcc + d); }
  std::span<double> v_half(int d) { return col(kVHalf + d); }
  std::span<double> rho() { return col(kRho); }
  std::span<const double> rho() const { return col(kRho); }
  std::span<double> p() { return col(kP); }
  std::span<const double> p() const { return col(kP); }
  std::span<double> m() { return col(kM); }
  std::span<const double> m() const { return col(kM); }
  std::span<double> drho() { return col(kDrho); }
  std::span<double> rho_half() { return col(kRhoHalf); }
  std::span<double> work() { return col(kWork); }
  std::span<double> grad_rho(int d) { return col(kGradRho + d); }
  std::span<const double> grad_rho(int d) const { return col(kGradRho + d); }
  std::span<double> shift(int d) { return col(kShift + d); }
  std::span<const double> shift(int d) const { return col(kShift + d); }
  std::span<double> corr(int k) { return col(kCorr + k); }
  std::span<const double> corr(int k) const { return col(kCorr + k); }
  std::span<std::uint64_t> id() { return id_; }
  std::span<const std::uint64_t> id() const { return id_; }

  /// One particle as kPacked doubles: every carried column, then the id's bits.
  static constexpr int kPacked = kNumCarried + 1;
  static_assert(sizeof(std::uint64_t) == sizeof(double));
  void pack(std::size_t i, double* out) const {
    for (int c = 0; c < kNumCarried; ++c) out[c] = cols_[c][i];
    std::memcpy(out + kNumCarried, &id_[i], sizeof(double));
  }
  void unpack(std::size_t i, const double* in) {
    for (int c = 0; c < kNumCarried; ++c) cols_[c][i] = in[c];
    std::memcpy(&id_[i], in + kNumCarried, sizeof(double));
  }
  /// Copy particle `from` over particle `to` (its carried columns).
  void copy(std::size_t from, std::size_t to) {
    for (int c = 0; c < kNumCarried; ++c) cols_[c][to] = cols_[c][from];
    id_[to] = id_[from];
  }

  /// Reorder every carried column: new[i] = old[perm[i]]. perm must be a
  /// permutation of [0, size()). Uses preallocated scratch; allocates nothing.
  void permute(std::span<const std::uint32_t> perm, Threading threading = Threading::serial) {
    assert(perm.size() == size());
    const long n = static_cast<long>(size());
    for (int k = 0; k < kNumCarried; ++k) {
      auto& c = cols_[k];
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
      for (long i = 0; i < n; ++i) scratch_[static_cast<std::size_t>(i)] = c[perm[static_cast<std::size_t>(i)]];
      c.swap(scratch_);
    }
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long i = 0; i < n; ++i) scratch_id_[static_cast<std::size_t>(i)] = id_[perm[static_cast<std::size_t>(i)]];
    id_.swap(scratch_id_);
  }

 private:
  std::array<std::vector<double>, kNumColumns> cols_;
  std::array<bool, kNumColumns> in_use_ = make_all_in_use();
  static constexpr std::array<bool, kNumColumns> make_all_in_use() {
    std::array<bool, kNumColumns> a{};
    for (bool& u : a) u = true;
    return a;
  }
  std::vector<std::uint64_t> id_;
  std::vector<double> scratch_;
  std::vector<std::uint64_t> scratch_id_;
  std::size_t owned_ = 0;
};

}  // namespace reefsph
