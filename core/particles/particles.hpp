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
/// Two of the pair inputs can be numbers instead of columns: masses that are
/// all the same (ColumnUse::mass false, uniform_mass()), and the pressure,
/// which is eq. (10) of the density at every step (ColumnUse::pressure
/// false: the single-precision loop works it out as it stages the
/// candidates). mass() and pressure() read either form.
///
/// With single-precision pairs the step's rates and shift (acceleration,
/// density rate, particle shift) are held in float (ColumnUse::narrow_rates,
/// 4 bytes a particle instead of 8 for each of five columns): the pair sums
/// they come from are float shares, so the rounding adds about 6e-8 of each
/// rate to the shares' 1e-6. The density gradients, this step's and the
/// step before's, are float too (ColumnUse::narrow_gradients): the
/// single-precision loop reads them rounded to float, so storing them
/// rounded changes no result. Code that runs in both precisions writes
/// these columns through rate(), loops over every particle with
/// with_rate_type(), and reads them with value(); acc(), drho(), shift() and
/// grad_rho() are the double columns alone. The mass is float too where the
/// masses differ (ColumnUse::narrow_mass): the staging rounds it to float;
/// the wall images, a crowded cell's double loop and the gauges read the
/// float, 6e-8 of a mass from the double it was rounded from.
///
/// Owned and halo particles: indices [0, owned()) are the particles this
/// process integrates; [owned(), size()) are read-only copies of neighbours'
/// particles (empty in a single-process run).
#pragma once

#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "core/particles/threading.hpp"

namespace reefsph {

/// A particle's global id: its index in the lattice the run filled, 32 bits
/// in memory (fill_water refuses more particles than that numbers), 64 in
/// the files.
using ParticleId = std::uint32_t;

/// Eq. (10), the pressure of density rho: c2 (rho - rho0), c2 = c0^2. The
/// one expression every pressure is worked out by (the lattice, each step's
/// equation of state, a set without a pressure column, the double pair
/// loops), so that a pressure worked out where it is read has the bits of
/// one stored.
inline double eq10_pressure(double rho, double c2, double rho0) { return c2 * (rho - rho0); }

/// Which of the optional columns a scheme uses (ParticleSet::use_columns).
struct ColumnUse {
  bool half_step = true;          // the leap-frog's half-step velocity and density (carried)
  bool lagged_gradient = true;    // the leap-frog's density gradient of the step before (carried)
  bool scratch = true;            // kWork: the Shepard filter's scratch
  bool regularisation = true;     // the density gradient and the shift (particle regularisation)
  bool correction = true;         // the corrected-gradient matrix (the gradient correction)
  bool narrow_rates = false;      // the rates and the shift in float (single-precision pairs)
  bool narrow_gradients = false;  // the density gradients in float (single-precision pairs on the cell lists)
  bool narrow_mass = false;       // the mass column in float (single-precision pairs on the cell lists)
  bool mass = true;               // kM, each particle's mass; false: every one weighs uniform_mass()
  bool pressure = true;           // kP; false: eq. (10) of the density wherever p is read (pressure())
};

/// One column in double or in float (ParticleSet::rate), written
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

  /// Keep the optional columns `use` names and free the others (positions,
  /// velocities, density and the rates are always in use). A column taken
  /// into use is sized to size(), its new entries zero. Every column is in
  /// use until this is called.
  void use_columns(const ColumnUse& use) {
    const auto was_in_use = in_use_;
    std::array<bool, kNumColumns> was_narrow{};
    for (int c = 0; c < kNumColumns; ++c) was_narrow[c] = narrow(c);
    auto set = [&](int first, int last, bool u) {
      for (int c = first; c < last; ++c) in_use_[c] = u;
    };
    set(kP, kP + 1, use.pressure);
    set(kM, kM + 1, use.mass);
    set(kVHalf, kRhoHalf + 1, use.half_step);
    set(kGradLag, kGradLag + D, use.lagged_gradient);
    set(kWork, kWork + 1, use.scratch);
    set(kGradRho, kShift + D, use.regularisation);
    set(kCorr, kNumColumns, use.correction);
    narrow_ = use.narrow_rates;
    narrow_grad_ = use.narrow_gradients;
    narrow_mass_ = use.narrow_mass;
    for (int c = 0; c < kNumColumns; ++c) {
      const bool as_double = in_use_[c] && !narrow(c), as_float = in_use_[c] && narrow(c);
      // A column kept in use keeps its values, converted when its type
      // changes (a checkpoint's lagged gradient, read as double).
      const bool kept = was_in_use[c] && in_use_[c];
      if (as_double) {
        if (kept && was_narrow[c]) cols_[c].assign(fcols_[c].begin(), fcols_[c].end());
        cols_[c].reserve(id_.capacity());
        cols_[c].resize(size(), 0.0);
      } else {
        if (kept && !was_narrow[c]) {
          fcols_[c].resize(cols_[c].size());
          for (std::size_t i = 0; i < cols_[c].size(); ++i) fcols_[c][i] = static_cast<float>(cols_[c][i]);
        }
        std::vector<double>().swap(cols_[c]);
      }
      if (as_float) {
        fcols_[c].reserve(id_.capacity());
        fcols_[c].resize(size(), 0.0f);
      } else {
        std::vector<float>().swap(fcols_[c]);
      }
    }
    // The permutation's scratch: a step-local column of doubles, or none,
    // and then the carried columns are permuted in place.
    scratch_ = -1;
    for (int c = kNumCarried; c < kNumColumns && scratch_ < 0; ++c)
      if (in_use_[c] && !narrow(c)) scratch_ = c;
    if (scratch_ < 0) {
      cycle_start_.reserve(bitmap_words(id_.capacity()));
      visited_.reserve(bitmap_words(id_.capacity()));
    } else {
      std::vector<std::uint64_t>().swap(cycle_start_);
      std::vector<std::uint64_t>().swap(visited_);
    }
  }
  bool in_use(int c) const { return in_use_[c]; }
  /// Column c is held in float (the rates and the shift with narrow_rates,
  /// the density gradients with narrow_gradients, the mass with narrow_mass).
  bool narrow(int c) const {
    return (narrow_ && ((c >= kAcc && c <= kDrho) || (c >= kShift && c < kShift + D))) ||
           (narrow_grad_ && ((c >= kGradLag && c < kGradLag + D) || (c >= kGradRho && c < kGradRho + D))) ||
           (narrow_mass_ && c == kM);
  }
  bool narrow_rates() const { return narrow_; }
  bool narrow_gradients() const { return narrow_grad_; }
  /// Columns allocated per particle slot, of doubles or of floats.
  int columns_in_use() const {
    int n = 0;
    for (bool u : in_use_) n += u ? 1 : 0;
    return n;
  }
  /// Bytes the columns take per particle slot (without the in-place
  /// permutation's two bits).
  std::size_t column_bytes() const {
    std::size_t b = 0;
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) b += narrow(c) ? sizeof(float) : sizeof(double);
    return b;
  }

  /// Reserve room for n particles (owned + halo); no allocation happens
  /// afterwards unless size() exceeds it.
  void reserve(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) narrow(c) ? fcols_[c].reserve(n) : cols_[c].reserve(n);
    if (scratch_ < 0) {
      cycle_start_.reserve(bitmap_words(n));
      visited_.reserve(bitmap_words(n));
    }
    id_.reserve(n);
  }
  void resize(std::size_t n) {
    for (int c = 0; c < kNumColumns; ++c)
      if (in_use_[c]) narrow(c) ? fcols_[c].resize(n, 0.0f) : cols_[c].resize(n, 0.0);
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
  /// Column c of floats (empty unless c is narrow and in use).
  std::span<const float> fcol(int c) const {
    assert(narrow(c) || !in_use_[c]);
    return fcols_[c];
  }
  /// A column that may be narrow (a rate, the shift, a density gradient) in
  /// whichever type it has.
  RateColumn rate(int c) {
    return narrow(c) ? RateColumn(nullptr, fcols_[c].data()) : RateColumn(cols_[c].data(), nullptr);
  }
  /// Particle i's value of column c, as double whatever the column's type.
  double value(int c, std::size_t i) const { return narrow(c) ? static_cast<double>(fcols_[c][i]) : cols_[c][i]; }
  /// Set particle i's value of column c (rounded to float where narrow(c)).
  void set_value(int c, std::size_t i, double v) {
    if (narrow(c))
      fcols_[c][i] = static_cast<float>(v);
    else
      cols_[c][i] = v;
  }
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
  std::span<ParticleId> id() { return id_; }
  std::span<const ParticleId> id() const { return id_; }

  /// Every particle's mass where the set holds no mass column.
  void set_uniform_mass(double m0) { m0_ = m0; }
  double uniform_mass() const { return m0_; }
  /// Eq. (10), p = c2 (rho - rho0): how pressure() works p out where the
  /// set holds no pressure column.
  void set_equation_of_state(double c2, double rho0) {
    c2_ = c2;
    rho0_ = rho0;
  }
  double eos_c2() const { return c2_; }
  double eos_rho0() const { return rho0_; }
  /// Particle i's mass and pressure, from their columns or, where a column
  /// is not in use, the uniform mass and eq. (10) of the density: p is
  /// eq. (10) of rho at every step (the lattice sets it so, and
  /// equation_of_state() after every change of rho), so either gives the
  /// same bits.
  double mass(std::size_t i) const { return in_use_[kM] ? value(kM, i) : m0_; }
  double pressure(std::size_t i) const {
    return in_use_[kP] ? cols_[kP][i] : eq10_pressure(cols_[kRho][i], c2_, rho0_);
  }

  /// One particle as packed_width() doubles: every carried column in use
  /// (a float one widened, exactly), then the id (exactly).
  int packed_width() const {
    int n = 1;
    for (int c = 0; c < kNumCarried; ++c) n += in_use_[c] ? 1 : 0;
    return n;
  }
  void pack(std::size_t i, double* out) const {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) *out++ = value(c, i);
    *out = static_cast<double>(id_[i]);  // exact: ids have 32 bits, doubles 53
  }
  void unpack(std::size_t i, const double* in) {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) set_value(c, i, *in++);
    id_[i] = static_cast<ParticleId>(*in);
  }
  /// Copy particle `from` over particle `to` (its carried columns).
  void copy(std::size_t from, std::size_t to) {
    for (int c = 0; c < kNumCarried; ++c)
      if (in_use_[c]) narrow(c) ? (void)(fcols_[c][to] = fcols_[c][from]) : (void)(cols_[c][to] = cols_[c][from]);
    id_[to] = id_[from];
  }

  /// Exchange the contents of two columns in use (no copy).
  void swap_columns(int a, int b) {
    assert(in_use_[a] && in_use_[b] && narrow(a) == narrow(b));
    cols_[a].swap(cols_[b]);
    fcols_[a].swap(fcols_[b]);
  }

  /// Reorder every carried column: new[i] = old[perm[i]]. perm must be a
  /// permutation of [0, size()). The step-local columns are left undefined:
  /// the first step-local column of doubles serves as the scratch (a step
  /// derives it after its sort), so the permutation allocates nothing. The
  /// columns without a scratch of their type (the float ones, and every
  /// column when no step-local column is double) are permuted in place, a
  /// cycle of the permutation at a time, columns shared among the threads:
  /// two bits a particle instead of a column.
  void permute(std::span<const std::uint32_t> perm, Threading threading = Threading::serial) {
    assert(perm.size() == size());
    const long n = static_cast<long>(size());
    const bool gather = scratch_ >= 0;
    if (gather) {
      auto& scratch = cols_[scratch_];
      for (int k = 0; k < kNumCarried; ++k) {
        if (!in_use_[k] || narrow(k)) continue;
        auto& c = cols_[k];
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
        for (long i = 0; i < n; ++i) scratch[static_cast<std::size_t>(i)] = c[perm[static_cast<std::size_t>(i)]];
        c.swap(scratch);
      }
      // The ids through the scratch as doubles (exact), then back.
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
      for (long i = 0; i < n; ++i)
        scratch[static_cast<std::size_t>(i)] = static_cast<double>(id_[perm[static_cast<std::size_t>(i)]]);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
      for (long i = 0; i < n; ++i)
        id_[static_cast<std::size_t>(i)] = static_cast<ParticleId>(scratch[static_cast<std::size_t>(i)]);
    }
    bool any_in_place = !gather;
    for (int k = 0; k < kNumCarried; ++k) any_in_place = any_in_place || (in_use_[k] && narrow(k));
    if (!any_in_place) return;
    mark_cycles(perm);
    // Task k < kNumCarried: column k; kNumCarried: the ids.
#pragma omp parallel for schedule(static, 1) if (threading == Threading::openmp)
    for (int k = 0; k <= kNumCarried; ++k) {
      if (k == kNumCarried) {
        if (!gather) permute_in_place(id_.data(), perm);
      } else if (in_use_[k] && narrow(k)) {
        permute_in_place(fcols_[k].data(), perm);
      } else if (in_use_[k] && !gather) {
        permute_in_place(cols_[k].data(), perm);
      }
    }
  }

 private:
  static constexpr std::size_t bitmap_words(std::size_t n) { return (n + 63) / 64; }
  /// cycle_start_: one bit at the first index of each cycle of perm longer
  /// than one (visited_ is the walk's record).
  void mark_cycles(std::span<const std::uint32_t> perm) {
    const std::size_t n = perm.size(), words = bitmap_words(n);
    cycle_start_.assign(words, 0);  // within the reserved capacity: no allocation
    visited_.assign(words, 0);
    auto seen = [&](std::size_t i) { return (visited_[i / 64] >> (i % 64)) & 1u; };
    for (std::size_t i = 0; i < n; ++i) {
      if (perm[i] == i || seen(i)) continue;
      cycle_start_[i / 64] |= std::uint64_t{1} << (i % 64);
      std::size_t j = i;
      do {
        visited_[j / 64] |= std::uint64_t{1} << (j % 64);
        j = perm[j];
      } while (j != i);
    }
  }
  /// new[i] = old[perm[i]] along each cycle mark_cycles() found.
  template <class T>
  void permute_in_place(T* c, std::span<const std::uint32_t> perm) const {
    for (std::size_t w = 0; w < cycle_start_.size(); ++w)
      for (std::uint64_t bits = cycle_start_[w]; bits != 0; bits &= bits - 1) {
        const std::size_t s = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        const T first = c[s];
        std::size_t j = s;
        for (std::size_t k = perm[j]; k != s; k = perm[j]) {
          c[j] = c[k];
          j = k;
        }
        c[j] = first;
      }
  }

  std::array<std::vector<double>, kNumColumns> cols_;
  std::array<std::vector<float>, kNumColumns> fcols_;  // the narrow columns
  std::array<bool, kNumColumns> in_use_ = make_all_in_use();
  bool narrow_ = false;
  bool narrow_grad_ = false;
  bool narrow_mass_ = false;
  int scratch_ = kAcc;                      // the column permute() borrows, or -1: in place
  std::vector<std::uint64_t> cycle_start_;  // in place: the first index of each cycle, one bit a particle
  std::vector<std::uint64_t> visited_;      // in place: the cycles' walk, one bit a particle
  static constexpr std::array<bool, kNumColumns> make_all_in_use() {
    std::array<bool, kNumColumns> a{};
    for (bool& u : a) u = true;
    return a;
  }
  std::vector<ParticleId> id_;
  std::size_t owned_ = 0;
  double m0_ = 0.0;               // the uniform mass, without a mass column
  double c2_ = 0.0, rho0_ = 0.0;  // eq. (10), without a pressure column
};

}  // namespace reefsph
