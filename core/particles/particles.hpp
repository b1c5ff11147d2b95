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
/// With single-precision pairs the step's rates and shift (acceleration,
/// density rate, particle shift) are held in float (ColumnUse::narrow_rates,
/// 4 bytes a particle instead of 8 for each of five columns): the pair sums
/// they come from are float shares, so the rounding adds about 6e-8 of each
/// rate to the shares' 1e-6. Code that runs in both precisions reads and
/// writes them through rate() or with_rate_type(); acc(), drho() and
/// shift() are the double columns alone.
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
#include <type_traits>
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
  bool narrow_rates = false;    // the rates and the shift in float (single-precision pairs)
};

/// One step-local column in double or in float (ParticleSet::rate), written
/// rounded to the column's type. A branch a store, for the per-particle
/// stores of the pair passes; loops over every particle take the column's
/// own type (ParticleSet::with_rate_type), reads elsewhere value().
class RateColumn {
 public:
  RateColumn(double* d, float* f) : d_(d), f_(f) {}
  /// Store v (rounded to float in a float column); returns what is stored.
  double set(std::size_t i, double v) const {
    if (f_) {
      f_[i] = static_cast<float>(v);
      return static_cast<double>(f_[i]);
    }
    d_[i] = v;
    return v;
  }

 private:
  double* d_;
  float* f_;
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
    narrow_ = use.narrow_rates;
    for (int c = 0; c < kNumColumns; ++c) {
      const bool as_double = in_use_[c] && !narrow(c), as_float = in_use_[c] && narrow(c);
      if (as_double) {
        cols_[c].reserve(id_.capacity());
        cols_[c].resize(size(), 0.0);
      } else {
        std::vector<double>().swap(cols_[c]);
      }
      if (as_float) {
        fcols_[c].reserve(id_.capacity());
        fcols_[c].resize(size(), 0.0f);
      } else {
        std::vector<float>().swap(fcols_[c]);
      }
    }
    // The permutation's scratch: a step-local column of doubles, or one of
    // its own when every step-local column in use is narrow.
    scratch_ = -1;
    for (int c = kNumCarried; c < kNumColumns && scratch_ < 0; ++c)
      if (in_use_[c] && !narrow(c)) scratch_ = c;
    if (scratch_ >= 0) {
      std::vector<double>().swap(spare_);
    } else {
      spare_.reserve(id_.capacity());
      spare_.resize(size(), 0.0);
    }
  }
  bool in_use(int c) const { return in_use_[c]; }
  /// Column c is held in float (the rates and the shift with narrow_rates).
  bool narrow(int c) const { return narrow_ && ((c >= kAcc && c <= kDrho) || (c >= kShift && c < kShift + D)); }
  bool narrow_rates() const { return narrow_; }
  /// Columns allocated per particle slot, of doubles or of floats.
  int columns_in_use() const {
    int n = 0;
    for (bool u : in_use_) n += u ? 1 : 0;
    return n;
  }
  /// Bytes the columns take per particle slot (the permutation's own
  /// scratch included when it has one).
  std::size_t column_bytes() const {
    std::size_t b = scratch_ < 0 ? sizeof(double) : 0;
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) b += narrow(c) ? sizeof(float) : sizeof(double);
    return b;
  }

  /// Reserve room for n particles (owned + halo); no allocation happens
  /// afterwards unless size() exceeds it.
  void reserve(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) narrow(c) ? fcols_[c].reserve(n) : cols_[c].reserve(n);
    if (scratch_ < 0) spare_.reserve(n);
    id_.reserve(n);
  }
  void resize(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) narrow(c) ? fcols_[c].resize(n, 0.0f) : cols_[c].resize(n, 0.0);
    if (scratch_ < 0) spare_.resize(n, 0.0);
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

  /// Column c of doubles (empty when c is narrow or not in use).
  std::span<double> col(int c) {
    assert(!narrow(c));
    return cols_[c];
  }
  std::span<const double> col(int c) const {
    assert(!narrow(c));
    return cols_[c];
  }
  double* data(int c) { return col(c).data(); }
  const double* data(int c) const { return col(c).data(); }
  /// Column c in its type T (float where narrow(c), double otherwise).
  template <class T>
  std::span<T> col_as(int c) {
    if constexpr (std::is_same_v<T, float>) {
      assert(narrow(c));
      return fcols_[c];
    } else {
      return col(c);
    }
  }
  /// A rate or shift column in whichever type it has.
  RateColumn rate(int c) {
    return narrow(c) ? RateColumn(nullptr, fcols_[c].data()) : RateColumn(cols_[c].data(), nullptr);
  }
  /// Particle i's value of column c, as double whatever the column's type.
  double value(int c, std::size_t i) const { return narrow(c) ? static_cast<double>(fcols_[c][i]) : cols_[c][i]; }
  /// fn(T{}) with T the type of the rate and shift columns (float with
  /// narrow_rates, double otherwise), for loops over every particle.
  template <class Fn>
  void with_rate_type(Fn&& fn) {
    if (narrow_)
      fn(float{});
    else
      fn(double{});
  }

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
  /// the first step-local column of doubles serves as the scratch (a step
  /// derives it after its sort), so the permutation allocates nothing and,
  /// unless every step-local column is narrow, needs no buffer of its own.
  void permute(std::span<const std::uint32_t> perm, Threading threading = Threading::serial) {
    assert(perm.size() == size());
    const long n = static_cast<long>(size());
    auto& scratch = scratch_ >= 0 ? cols_[scratch_] : spare_;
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
  std::array<std::vector<float>, kNumColumns> fcols_;  // the narrow columns
  std::array<bool, kNumColumns> in_use_ = make_all_in_use();
  bool narrow_ = false;
  int scratch_ = kAcc;         // the column permute() borrows, or -1: spare_
  std::vector<double> spare_;  // the permutation's scratch when no step-local double column is in use
  static constexpr std::array<bool, kNumColumns> make_all_in_use() {
    std::array<bool, kNumColumns> a{};
    for (bool& u : a) u = true;
    return a;
  }
  std::vector<std::uint64_t> id_;
  std::size_t owned_ = 0;
};

}  // namespace reefsph
