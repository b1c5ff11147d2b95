/// \file particles.hpp
/// Structure-of-arrays particle storage.
///
/// Hot fields, read and written inside the neighbour loops (positions,
/// velocities, density, pressure, mass, rates), are separate columns of
/// doubles; the cold field (global id) is kept apart. The columns fall in
/// two groups:
///   - carried, [0, kNumCarried): a particle's state from one step to the
///     next. They are permuted with the particle (permute(), through one
///     permutation, so nothing else keeps its own copy of the particle
///     order), sent with it to another rank or as a halo copy (pack()), and
///     written to checkpoints. The pair inputs (position, velocity, density,
///     pressure, mass) come first; the leap-frog's half-step velocity and
///     density follow, and only the leap-frog carries them, then the
///     density gradient of the step before, which the leap-frog's one pass
///     reads for Antuono's diffusion.
///   - step-local, [kNumCarried, kNumColumns): written and then read within
///     one step, after the step's sort (rates, scratch, the regularisation
///     pass's results): neither permuted nor sent nor checkpointed.
/// A scheme allocates only the columns it uses (use_columns()): the others
/// stay empty, and their spans are empty too, so a pass must not touch them.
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

/// Which of the optional columns a scheme uses (ParticleSet::use_columns).
struct ColumnUse {
  bool half_step = true;        // the leap-frog's half-step velocity and density (carried)
  bool lagged_gradient = true;  // the leap-frog's density gradient of the step before (carried)
  bool scratch = true;          // kWork: the Shepard filter's scratch
  bool regularisation = true;   // the density gradient and the shift (particle regularisation)
  bool correction = true;       // the corrected-gradient matrix (the gradient correction)
};

template <int D>
class ParticleSet {
 public:
  /// Named columns. Vector fields occupy D consecutive columns.
  enum Column : int {
    kX = 0,                 // position, m
    kV = kX + D,            // velocity, m/s
    kRho = kV + D,          // density, kg/m^3
    kP,                     // pressure, Pa
    kM,                     // mass, kg (per unit depth in 2D)
    kVHalf,                 // leap-frog half-step velocity, m/s
    kRhoHalf = kVHalf + D,  // leap-frog half-step density, kg/m^3
    kGradLag,               // the step before's renormalised density gradient, kg/m^4 (leap-frog, Antuono)
    kAcc = kGradLag + D,    // acceleration, m/s^2 (step-local from here on)
    kDrho = kAcc + D,       // density rate, kg/m^3/s
    kWork,                  // scratch for passes that must not overwrite inputs
    kGradRho,               // renormalised density gradient, kg/m^4 (delta-SPH diffusion)
    kShift = kGradRho + D,  // particle shift of this step, m
    kCorr = kShift + D,     // corrected-gradient matrix L (xx, xy, yy in 2D)
    kNumColumns = kCorr + D * (D + 1) / 2,
    kNumCarried = kAcc  // columns [0, kNumCarried) are a particle's state
  };

  /// Keep the optional columns `use` names and free the others (the pair
  /// inputs and the rates are always in use). A column taken into use is
  /// sized to size(), its new entries zero. Every column is in use until
  /// this is called.
  void use_columns(const ColumnUse& use) {
    auto set = [&](int first, int last, bool u) {
      for (int c = first; c < last; ++c) in_use_[c] = u;
    };
    set(kVHalf, kRhoHalf + 1, use.half_step);
    set(kGradLag, kGradLag + D, use.lagged_gradient);
    set(kWork, kWork + 1, use.scratch);
    set(kGradRho, kShift + D, use.regularisation);
    set(kCorr, kNumColumns, use.correction);
    for (int c = 0; c < kNumColumns; ++c) {
      if (in_use_[c]) {
        cols_[c].reserve(id_.capacity());
        cols_[c].resize(size(), 0.0);
      } else {
        std::vector<double>().swap(cols_[c]);
      }
    }
  }
  bool in_use(int c) const { return in_use_[c]; }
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
  }
  void resize(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) cols_[c].resize(n, 0.0);
    id_.resize(n, 0);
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
  std::span<const double> drho() const { return col(kDrho); }
  std::span<double> rho_half() { return col(kRhoHalf); }
  std::span<double> work() { return col(kWork); }
  std::span<const double> work() const { return col(kWork); }
  std::span<double> grad_rho(int d) { return col(kGradRho + d); }
  std::span<double> grad_rho_lagged(int d) { return col(kGradLag + d); }
  std::span<const double> grad_rho(int d) const { return col(kGradRho + d); }
  std::span<double> shift(int d) { return col(kShift + d); }
  std::span<const double> shift(int d) const { return col(kShift + d); }
  std::span<double> corr(int k) { return col(kCorr + k); }
  std::span<const double> corr(int k) const { return col(kCorr + k); }
  std::span<std::uint64_t> id() { return id_; }
  std::span<const std::uint64_t> id() const { return id_; }

  /// One particle as packed_width() doubles: every carried column in use,
  /// then the id's bits.
  int packed_width() const {
    int n = 1;
    for (int c = 0; c < kNumCarried; ++c) n += in_use_[c] ? 1 : 0;
    return n;
  }
  static_assert(sizeof(std::uint64_t) == sizeof(double));
  void pack(std::size_t i, double* out) const {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) *out++ = cols_[c][i];
    std::memcpy(out, &id_[i], sizeof(double));
  }
  void unpack(std::size_t i, const double* in) {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) cols_[c][i] = *in++;
    std::memcpy(&id_[i], in, sizeof(double));
  }
  /// Copy particle `from` over particle `to` (its carried columns).
  void copy(std::size_t from, std::size_t to) {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) cols_[c][to] = cols_[c][from];
    id_[to] = id_[from];
  }

  /// Exchange the contents of two columns in use (no copy).
  void swap_columns(int a, int b) {
    assert(in_use_[a] && in_use_[b]);
    cols_[a].swap(cols_[b]);
  }

  /// Reorder every carried column: new[i] = old[perm[i]]. perm must be a
  /// permutation of [0, size()). The step-local columns are left undefined:
  /// the acceleration column serves as the scratch (a step derives it after
  /// its sort), so the permutation allocates nothing and needs no buffer of
  /// its own.
  void permute(std::span<const std::uint32_t> perm, Threading threading = Threading::serial) {
    assert(perm.size() == size());
    const long n = static_cast<long>(size());
    auto& scratch = cols_[kAcc];
    for (int k = 0; k < kNumCarried; ++k) {
      if (!in_use_[k]) continue;
      auto& c = cols_[k];
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
      for (long i = 0; i < n; ++i) scratch[static_cast<std::size_t>(i)] = c[perm[static_cast<std::size_t>(i)]];
      c.swap(scratch);
    }
    // The ids through the scratch's bytes, then back.
    double* const bits = scratch.data();
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long i = 0; i < n; ++i) std::memcpy(bits + i, &id_[perm[static_cast<std::size_t>(i)]], sizeof(double));
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long i = 0; i < n; ++i) std::memcpy(&id_[static_cast<std::size_t>(i)], bits + i, sizeof(double));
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
  std::size_t owned_ = 0;
};

}  // namespace reefsph
