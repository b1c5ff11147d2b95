/// \file wall_ghosts.hpp
/// Walls that complete the kernel (scene key walls.model = "ghosts").
///
/// Next to a repulsive-layer wall (eq. 13) a particle's kernel is cut: the
/// pair sums miss the part of the support behind the wall, so the pressure
/// term pushes near-wall particles into the wall, their density rises, and
/// shifting and free-surface detection see a surface where there is a wall.
/// Here the missing part is filled with mirror images of the particle's own
/// neighbours in the wall (Walls::mirrors): an image b' of neighbour b has
/// - the mirrored position and, for free slip, the mirrored velocity (the
///   normal part relative to the wall reversed: a moving paddle's too);
/// - the pressure extrapolated hydrostatically from b, p_b' = p_b + rho0
///   g . (r_b' - r_b), and the density of eq. (10) for it (the extrapolation
///   of Adami, Hu & Adams 2012, with the wall's own acceleration left out);
/// - b's mass;
/// - particle a's own corrected-gradient matrix (PressureCorrected): the
///   images complete a's support, and the correction is a's.
/// Images count only where they lie within the support of the particle, and
/// only neighbours in front of the wall have them. In a tank's corner the
/// double image (through both walls) fills the quadrant behind both. Since
/// an image is never nearer than its original, a particle's images come from
/// the cells its own pair loop visits.
///
/// The images enter the momentum and continuity sums (the scheme's own terms,
/// evaluated on them) and the renormalisation sums that shifting and the
/// free-surface test use; not the density diffusion or Shepard smoothing. The
/// sums of each particle's images are added to its pair sums after them, in a
/// fixed order, so results stay bitwise the same at any ranks x threads.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry/walls.hpp"
#include "core/particles/cell_list.hpp"
#include "core/physics/pair_loop.hpp"

namespace reefsph {

/// What the images' fields are extrapolated with.
struct GhostFluid {
  double rho0;
  double c0;
  Vec2 g;  // gravity vector, m/s^2
};

namespace detail {

/// Which mirrors an image goes through, packed with the neighbour's index
/// into one recorded entry: b | kind << 30 (0: wall 0, 1: wall 1, 2: both).
constexpr int kImageKindShift = 30;
constexpr std::uint32_t kImageIndexMask = (std::uint32_t{1} << kImageKindShift) - 1;

/// Where a scan writes the images it finds, in summation order; `n` counts
/// them all, also those past `cap`.
struct ImageRecord {
  std::uint32_t* out;
  int cap;
  int n = 0;
};

/// The image sums of one particle, fed one candidate image at a time.
template <class Kernel, class Terms>
class ImageSummer {
 public:
  static constexpr int B = kBlock;
  ImageSummer(const FieldView<2>& f, const Kernel& kernel, const Terms& terms, std::size_t a, const Walls::Mirrors& mir,
              const GhostFluid& fl)
      : f_(f), kernel_(kernel), terms_(terms), mir_(mir), fl_(fl), xa_(f.x[0][a], f.x[1][a]) {
    for (int d = 0; d < 2; ++d) {
      L_.x[d][0] = f.x[d][a];
      L_.v[d][0] = f.v[d][a];
    }
    L_.rho[0] = f.rho[a];
    L_.p[0] = f.pressure(static_cast<int>(a));
    L_.m[0] = f.mass(static_cast<int>(a));
    for (double& z : L_.zero) z = 0.0;
    // The corrected-gradient matrix where the scheme has one (its columns are
    // empty otherwise): the identity in its place.
    for (int k = 0; k < 3; ++k) L_.corr[k][0] = f.L[k] ? f.L[k][a] : (k == 1 ? 0.0 : 1.0);
    s2_ = kernel.support() * kernel.support();
    inv_c2_ = 1.0 / (fl.c0 * fl.c0);
  }
  /// The image of b of the given kind, added when it lies within the
  /// support (true); b must be in front of the walls it goes through.
  bool add(std::uint32_t b, int kind) {
    const bool through0 = kind != 1, through1 = kind != 0;
    const Vec2 xb(f_.x[0][b], f_.x[1][b]);
    Vec2 xi = xb, vi(f_.v[0][b], f_.v[1][b]);
    if (through0) {
      xi = mir_.m[0].image(xi);
      vi = mir_.m[0].image_velocity(vi);
    }
    if (through1) {
      xi = mir_.m[1].image(xi);
      vi = mir_.m[1].image_velocity(vi);
    }
    const Vec2 dx = xa_ - xi;
    const double r2 = dx.x() * dx.x() + dx.y() * dx.y();
    if (r2 >= s2_) return false;
    const double head = fl_.rho0 * fl_.g.dot(xi - xb);  // rho0 g . (r_b' - r_b), Pa
    const int j = n_ + 1;
    L_.x[0][j] = xi.x();
    L_.x[1][j] = xi.y();
    L_.v[0][j] = vi.x();
    L_.v[1][j] = vi.y();
    L_.p[j] = f_.pressure(static_cast<int>(b)) + head;
    L_.rho[j] = f_.rho[b] + head * inv_c2_;
    L_.m[j] = f_.mass(static_cast<int>(b));
    for (int k = 0; k < 3; ++k) L_.corr[k][j] = L_.corr[k][0];
    idx_[n_] = static_cast<std::uint32_t>(j);
    r2s_[n_++] = r2;
    if (n_ == B) flush();
    return true;
  }
  Accumulator<2> total() {
    flush();
    return sum_.total();
  }

 private:
  void flush() {
    if (n_ == 0) return;
    for (int j = 0; j < n_; ++j) {
      const double r = std::sqrt(r2s_[j]);
      F_[j] = kernel_.F(r);
      if constexpr (Terms::needs_W) W_[j] = kernel_.W(r);
    }
    const FieldView<2> lf{{L_.x[0], L_.x[1]},
                          {L_.v[0], L_.v[1]},
                          L_.rho,
                          L_.p,
                          L_.m,
                          {L_.zero, L_.zero},
                          {L_.corr[0], L_.corr[1], L_.corr[2]},
                          {nullptr, nullptr},
                          nullptr,
                          0.0,
                          0.0,
                          0.0};  // the mass and pressure columns are local: no uniform mass, no eq. (10)
    sum_.add(lf, 0, idx_, F_, W_, n_, terms_);
    n_ = 0;
  }
  // A small field view: entry 0 is particle a, entries 1..n the images of one block.
  struct Local {
    double x[2][B + 1], v[2][B + 1], rho[B + 1], p[B + 1], m[B + 1], zero[B + 1], corr[3][B + 1];
  };
  const FieldView<2>& f_;
  const Kernel& kernel_;
  const Terms& terms_;
  const Walls::Mirrors& mir_;
  const GhostFluid& fl_;
  Vec2 xa_;
  double s2_, inv_c2_;
  Local L_;
  std::uint32_t idx_[B];
  alignas(64) double r2s_[B], F_[B], W_[B];
  int n_ = 0;
  Summer<2, Terms> sum_;
};

}  // namespace detail

/// The sums of `terms` over the wall images of particle a's neighbours,
/// found by scanning the cells around a. With `record`, the images found
/// are also written there, in summation order, for ghost_sums_replay.
/// Screened: candidates tested against a's own image first (below);
/// unscreened, the reference: every candidate imaged and tested.
template <bool Screened = true, class Kernel, class Terms>
Accumulator<2> ghost_sums(const CellList<2>& cells, const FieldView<2>& f, const Kernel& kernel, const Terms& terms,
                          std::size_t a, const Walls::Mirrors& mir, const GhostFluid& fl,
                          detail::ImageRecord* record = nullptr) {
  if (mir.count == 0) return {};
  detail::ImageSummer<Kernel, Terms> sum(f, kernel, terms, a, mir, fl);
  const Vec2 xa(f.x[0][a], f.x[1][a]);
  const auto stencil = cells.stencil(cells.cell_of(a));
  // Images through wall 0, through wall 1, and through both (a corner).
  const int images = mir.count == 2 ? 3 : 1;
  // A mirror is an isometry, so b's image lies within a's support exactly
  // when b lies within the support of a's own image through the same walls
  // in the reverse order: one distance to one point a candidate, ahead of
  // add()'s exact test, which decides. The support is taken a millionth
  // wider here (rounding moves the two distances by about 1e-13 of the
  // support), so this test never drops an image add() takes.
  const double reach2 = kernel.support() * kernel.support() * (1.0 + 1e-6);
  for (int im = 0; im < images; ++im) {
    const bool through0 = im != 1, through1 = im != 0;
    Vec2 q = xa;
    if (through1) q = mir.m[1].image(q);
    if (through0) q = mir.m[0].image(q);
    auto visit = [&](std::uint32_t b0, std::uint32_t b1) {
      for (std::uint32_t b = b0; b < b1; ++b) {
        const double qx = q.x() - f.x[0][b], qy = q.y() - f.x[1][b];
        if (Screened && qx * qx + qy * qy >= reach2) continue;
        const Vec2 xb(f.x[0][b], f.x[1][b]);
        if (through0 && mir.m[0].side(xb) < 0.0) continue;
        if (through1 && mir.m[1].side(xb) < 0.0) continue;
        if (!sum.add(b, im) || !record) continue;
        if (record->n < record->cap)
          record->out[record->n] = b | static_cast<std::uint32_t>(im) << detail::kImageKindShift;
        ++record->n;
      }
    };
    for (const auto nb : stencil) {
      if (nb < 0) continue;
      const auto c = static_cast<std::size_t>(nb);
      visit(cells.begin(c), cells.end(c));
      visit(cells.halo_begin(c), cells.halo_end(c));
    }
  }
  return sum.total();
}

/// The same sums over images recorded by ghost_sums at the same positions
/// (other fields may have changed): the same images in the same order and
/// blocks, so bitwise the sums a new scan would give.
template <class Kernel, class Terms>
Accumulator<2> ghost_sums_replay(const FieldView<2>& f, const Kernel& kernel, const Terms& terms, std::size_t a,
                                 const Walls::Mirrors& mir, const GhostFluid& fl, const std::uint32_t* entries,
                                 int count) {
  if (count == 0) return {};
  detail::ImageSummer<Kernel, Terms> sum(f, kernel, terms, a, mir, fl);
  for (int k = 0; k < count; ++k)
    sum.add(entries[k] & detail::kImageIndexMask, static_cast<int>(entries[k] >> detail::kImageKindShift));
  return sum.total();
}

/// The wall images of one time step. begin_step() finds every owned
/// particle's mirrors once; the first pass of the step that asks for a
/// particle's images scans the cells and records them; the step's later
/// passes, which see the same positions, replay them (ghost_sums_replay).
/// Storage is a fixed number of slots per particle that has mirrors; a
/// particle with more images than slots is scanned at every pass of that
/// step, and the slots grow at the next begin_step().
class WallImages {
 public:
  explicit WallImages(int slots = 32) : slots_(slots) {}
  /// Particles with mirrors get a slot; positions must not change until the
  /// step's last image pass.
  void begin_step(const Walls& walls, const CellList<2>& cells, const FieldView<2>& f, std::size_t n_owned,
                  std::size_t n_total, Threading threading) {
    grow();
    // One bit a particle (it has mirrors), a word of 64 particles at a time
    // so that no two threads write one word; slots numbered in particle
    // order, a word's first slot kept beside it.
    const std::size_t words = (n_owned + 63) / 64;
    mirrored_.resize(words);
    first_slot_.resize(words);
    const long nw = static_cast<long>(words);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long w = 0; w < nw; ++w) {
      std::uint64_t bits = 0;
      const std::size_t i0 = static_cast<std::size_t>(w) * 64, i1 = std::min(i0 + 64, n_owned);
      for (std::size_t i = i0; i < i1; ++i) {
        const Vec2 x(f.x[0][i], f.x[1][i]);
        if (walls.mirrored(x, cells.cell_of(i))) bits |= std::uint64_t{1} << (i - i0);
      }
      mirrored_[static_cast<std::size_t>(w)] = bits;
    }
    int used = 0;
    for (std::size_t w = 0; w < words; ++w) {
      first_slot_[w] = used;
      used += std::popcount(mirrored_[w]);
    }
    const long n = static_cast<long>(n_owned);
    if (static_cast<std::size_t>(used) > mirrors_.size()) {
      mirrors_.resize(static_cast<std::size_t>(used) + static_cast<std::size_t>(used) / 4);
      count_.resize(mirrors_.size());
      entries_.resize(mirrors_.size() * static_cast<std::size_t>(slots_));
    }
    used_ = used;
    // The mirrors are found again for the particles that have them (about
    // one in ten), so that the first pass stores one bit per particle
    // instead of a 104-byte Mirrors for every particle.
    // Indices past the packed entry's room cannot be recorded: scan them.
    const bool recordable = n_total <= detail::kImageIndexMask;
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long i = 0; i < n; ++i) {
      const int s = slot(static_cast<std::size_t>(i));
      if (s < 0) continue;
      const Vec2 x(f.x[0][i], f.x[1][i]);
      mirrors_[static_cast<std::size_t>(s)] = walls.mirrors(x, cells.cell_of(static_cast<std::size_t>(i)));
      count_[static_cast<std::size_t>(s)] = recordable ? kUnrecorded : kScan;
    }
  }
  /// -1: particle a has no mirrors.
  int slot(std::size_t a) const {
    const std::uint64_t bits = mirrored_[a / 64], below = (std::uint64_t{1} << (a % 64)) - 1;
    if (((bits >> (a % 64)) & 1u) == 0) return -1;
    return first_slot_[a / 64] + std::popcount(bits & below);
  }
  const Walls::Mirrors& mirrors(int s) const { return mirrors_[static_cast<std::size_t>(s)]; }
  /// The recorded images of slot s, or nullptr if they must be scanned
  /// (record() then tells where a scan may record them).
  const std::uint32_t* replay(int s, int& count) const {
    count = count_[static_cast<std::size_t>(s)];
    return count >= 0 ? entries_.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(slots_) : nullptr;
  }
  /// Where the scan of slot s records its images (nullptr: do not record).
  detail::ImageRecord* record(int s, detail::ImageRecord& rec) {
    if (count_[static_cast<std::size_t>(s)] != kUnrecorded) return nullptr;
    rec = {entries_.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(slots_), slots_, 0};
    return &rec;
  }
  /// After a recording scan of slot s.
  void recorded(int s, const detail::ImageRecord& rec) {
    count_[static_cast<std::size_t>(s)] = rec.n <= rec.cap ? rec.n : -rec.n;  // -n: overflowed
  }
  int slots() const { return slots_; }

 private:
  static constexpr int kUnrecorded = -1;
  static constexpr int kScan = std::numeric_limits<int>::min();
  /// More slots when the last step overflowed them.
  void grow() {
    int need = 0;
    for (int s = 0; s < used_; ++s)
      if (count_[static_cast<std::size_t>(s)] < kUnrecorded && count_[static_cast<std::size_t>(s)] != kScan)
        need = std::max(need, -count_[static_cast<std::size_t>(s)]);
    if (need > slots_) {
      slots_ = need + need / 4 + 1;
      entries_.assign(mirrors_.size() * static_cast<std::size_t>(slots_), 0);
    }
  }
  int slots_;
  int used_ = 0;
  std::vector<std::uint64_t> mirrored_;  // bit a % 64 of word a / 64: particle a has mirrors
  std::vector<int> first_slot_;          // the slot of each word's first particle with mirrors
  std::vector<Walls::Mirrors> mirrors_;
  std::vector<int> count_;
  std::vector<std::uint32_t> entries_;
};

/// acc plus the sums of the wall images (every field the terms write).
inline Accumulator<2> plus(Accumulator<2> acc, const Accumulator<2>& g) {
  for (int d = 0; d < 2; ++d) {
    acc.a[d] += g.a[d];
    acc.gc[d] += g.gc[d];
    acc.gr[d] += g.gr[d];
    acc.gt[d] += g.gt[d];
  }
  acc.drho += g.drho;
  acc.num += g.num;
  acc.den += g.den;
  for (int k = 0; k < kSym<2>; ++k) acc.M[k] += g.M[k];
  return acc;
}

}  // namespace reefsph
