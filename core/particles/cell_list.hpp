/// \file cell_list.hpp
/// Cell lists with cells of side 2h whose particles are stored in the Morton
/// order of their cell.
///
/// The grid is fixed at set-up (origin, cell size, cell counts) and shared by
/// every process, so a cell means the same region everywhere. build() sorts
/// the particle set by (Morton rank of the cell, global id): a deterministic
/// order that does not depend on how particles arrived, which keeps neighbour
/// sums in the same order whatever the decomposition or thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/geometry/vec.hpp"
#include "core/particles/particles.hpp"
#include "core/particles/threading.hpp"

namespace reefsph {

/// Interleave the bits of D cell coordinates (Morton / Z-order key).
template <int D>
std::uint64_t morton_key(const std::array<std::uint32_t, D>& c) {
  std::uint64_t key = 0;
  constexpr int bits = 64 / D;
  for (int b = 0; b < bits; ++b)
    for (int d = 0; d < D; ++d) key |= static_cast<std::uint64_t>((c[d] >> b) & 1u) << (b * D + d);
  return key;
}

template <int D>
struct Grid {
  Vec<D> origin = Vec<D>::Zero();
  double cell = 1.0;
  std::array<int, D> n{};

  std::size_t cells() const {
    std::size_t c = 1;
    for (int d = 0; d < D; ++d) c *= static_cast<std::size_t>(n[d]);
    return c;
  }
  /// Cell coordinate along d of coordinate x, clamped into the grid (a
  /// particle outside the grid is caught by the simulation's loss check).
  int coord(int d, double x) const {
    const int c = static_cast<int>(std::floor((x - origin[d]) / cell));
    return std::clamp(c, 0, n[d] - 1);
  }
  std::size_t linear(const std::array<int, D>& c) const {
    std::size_t l = 0;
    for (int d = D - 1; d >= 0; --d) l = l * static_cast<std::size_t>(n[d]) + c[d];
    return l;
  }
  std::array<int, D> coords(std::size_t l) const {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) {
      c[d] = static_cast<int>(l % static_cast<std::size_t>(n[d]));
      l /= static_cast<std::size_t>(n[d]);
    }
    return c;
  }
  /// A grid of cells of side `cell` covering [lo, hi].
  static Grid cover(const Vec<D>& lo, const Vec<D>& hi, double cell) {
    Grid g;
    g.origin = lo;
    g.cell = cell;
    for (int d = 0; d < D; ++d) g.n[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / cell)));
    return g;
  }
};

template <int D>
class CellList {
 public:
  static constexpr int kStencil = D == 2 ? 9 : 27;

  /// Allocate for the grid and up to `capacity` particles.
  void setup(const Grid<D>& grid, std::size_t capacity) {
    grid_ = grid;
    const std::size_t nc = grid.cells();
    if (nc > (std::size_t{1} << 31)) throw std::runtime_error("cell grid too large");
    // Rank the cells by Morton key.
    std::vector<std::uint64_t> key(nc);
    for (std::size_t l = 0; l < nc; ++l) {
      const auto c = grid.coords(l);
      std::array<std::uint32_t, D> u{};
      for (int d = 0; d < D; ++d) u[d] = static_cast<std::uint32_t>(c[d]);
      key[l] = morton_key<D>(u);
    }
    linear_of_rank_.resize(nc);
    std::iota(linear_of_rank_.begin(), linear_of_rank_.end(), 0u);
    std::sort(linear_of_rank_.begin(), linear_of_rank_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    rank_of_linear_.resize(nc);
    for (std::size_t r = 0; r < nc; ++r) rank_of_linear_[linear_of_rank_[r]] = static_cast<std::uint32_t>(r);
    owned_start_.assign(nc + 1, 0);
    halo_start_.assign(nc + 1, 0);
    reserve(capacity);
  }

  void reserve(std::size_t capacity) {
    cell_of_.reserve(capacity);
    perm_.reserve(capacity);
  }

  /// Sort `ps` into cell order and rebuild the cell ranges. Owned particles
  /// [0, owned) and halo particles [owned, size) are sorted separately, so
  /// each keeps its own contiguous block; a cell's particles are its owned
  /// range followed by its halo range. The order is unique (a stable sort by
  /// cell, then id within each cell), so it is the same at any thread count.
  void build(ParticleSet<D>& ps, Threading threading = Threading::serial) {
    const std::size_t n = ps.size();
    cell_of_.resize(n);
    perm_.resize(n);
    const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (threading == Threading::openmp)
    for (long li = 0; li < ln; ++li) {
      const auto i = static_cast<std::size_t>(li);
      std::array<int, D> c{};
      for (int d = 0; d < D; ++d) c[d] = grid_.coord(d, ps.x(d)[i]);
      cell_of_[i] = rank_of_linear_[grid_.linear(c)];
    }
    sort_block(ps, 0, ps.owned(), owned_start_, threading);
    sort_block(ps, ps.owned(), n, halo_start_, threading);
    ps.permute(perm_, threading);
  }

  const Grid<D>& grid() const { return grid_; }
  /// Morton rank of the cell with coordinates c.
  std::size_t rank_of(const std::array<int, D>& c) const { return rank_of_linear_[grid_.linear(c)]; }
  /// Morton rank of the cell holding x (clamped into the grid).
  std::size_t rank_of_point(const Vec<D>& x) const {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) c[d] = grid_.coord(d, x[d]);
    return rank_of(c);
  }
  /// Morton rank of the cell the last build() sorted particle i (its index
  /// after the sort) into: the cell of its position until the particles move,
  /// without recomputing it from the position.
  std::size_t cell_of(std::size_t i) const { return cell_of_[perm_[i]]; }
  std::size_t cells() const { return grid_.cells(); }
  /// Cell coordinates of the cell with Morton rank r.
  std::array<int, D> cell_coords(std::size_t r) const { return grid_.coords(linear_of_rank_[r]); }
  /// Owned particles of the cell with Morton rank r: [begin(r), end(r)).
  std::uint32_t begin(std::size_t r) const { return owned_start_[r]; }
  std::uint32_t end(std::size_t r) const { return owned_start_[r + 1]; }
  /// The cells [first, last) of share k of n: those whose owned particles
  /// begin in [k N / n, (k + 1) N / n), N the owned particles, so each share
  /// holds a contiguous n-th of them rounded to whole cells, and the n
  /// shares cover every cell once. A pair loop that gives thread k share k
  /// works on about the particles a loop over particles with
  /// schedule(static) gives it, as a rank works on its slab.
  std::pair<std::size_t, std::size_t> share(int k, int n) const {
    const std::size_t nc = cells();
    const std::uint64_t owned = owned_start_.empty() ? 0 : owned_start_[nc];
    auto first = [&](int s) -> std::size_t {
      if (s >= n) return nc;
      const auto target = static_cast<std::uint32_t>(owned * static_cast<std::uint64_t>(s) / static_cast<unsigned>(n));
      return static_cast<std::size_t>(std::lower_bound(owned_start_.begin(), owned_start_.begin() + nc, target) -
                                      owned_start_.begin());
    };
    return {first(k), first(k + 1)};
  }
  /// Halo particles of the cell with Morton rank r.
  std::uint32_t halo_begin(std::size_t r) const { return halo_start_[r]; }
  std::uint32_t halo_end(std::size_t r) const { return halo_start_[r + 1]; }
  /// fn(i) for every particle of cell r, owned then halo.
  template <class Fn>
  void for_each_in(std::size_t r, Fn&& fn) const {
    for (auto i = begin(r); i < end(r); ++i) fn(i);
    for (auto i = halo_begin(r); i < halo_end(r); ++i) fn(i);
  }
  /// Morton ranks of the 3 x 3 cells around cell rank r (-1 outside the
  /// grid), x fastest. Worked out at each call (nine loads, once a cell a
  /// pass) rather than stored: a table of them would weigh 36 bytes a cell,
  /// about 10 bytes a particle in a flume whose grid covers the air.
  std::array<std::int32_t, kStencil> stencil(std::size_t r) const {
    static_assert(D == 2, "the stencil is worked out for two dimensions, the engine's");
    std::array<std::int32_t, kStencil> out{};
    const long nx = grid_.n[0], ny = grid_.n[1];
    const long l = linear_of_rank_[r], cx = l % nx, cy = l / nx;
    std::size_t k = 0;
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx, ++k) {
        const bool inside = cx + dx >= 0 && cx + dx < nx && cy + dy >= 0 && cy + dy < ny;
        out[k] = inside ? static_cast<std::int32_t>(rank_of_linear_[static_cast<std::size_t>(l + dy * nx + dx)]) : -1;
      }
    return out;
  }
  /// Particles, owned and halo, in the cells of `stencil`.
  std::size_t stencil_particles(std::span<const std::int32_t> stencil) const {
    std::size_t total = 0;
    for (const auto nb : stencil) {
      if (nb < 0) continue;
      const auto c = static_cast<std::size_t>(nb);
      total += (end(c) - begin(c)) + (halo_end(c) - halo_begin(c));
    }
    return total;
  }
  /// The permutation applied by the last build(): new[i] = old[perm[i]].
  std::span<const std::uint32_t> last_permutation() const { return perm_; }

 private:
  /// Stable counting sort of [lo, hi) by cell rank into perm_[lo, hi), then
  /// each cell ordered by global id; start[r] are absolute indices. Threaded,
  /// the range is cut into one chunk per thread: each counts its chunk's
  /// cells, the chunks' counts are laid out cell by cell in chunk order, and
  /// each places its particles, which is the serial sort's order exactly.
  void sort_block(const ParticleSet<D>& ps, std::size_t lo, std::size_t hi, std::vector<std::uint32_t>& start,
                  Threading threading) {
    const std::size_t nc = grid_.cells();
    const int chunks = threading == Threading::openmp && hi - lo > 4096 ? std::min(max_threads(), kMaxChunks) : 1;
    if (chunk_count_.size() < static_cast<std::size_t>(chunks) * nc)
      chunk_count_.resize(static_cast<std::size_t>(chunks) * nc);
    const std::size_t len = hi - lo;
    auto chunk_lo = [&](int t) { return lo + len * static_cast<std::size_t>(t) / static_cast<std::size_t>(chunks); };
#pragma omp parallel for schedule(static, 1) num_threads(chunks) if (chunks > 1)
    for (int t = 0; t < chunks; ++t) {
      std::uint32_t* count = chunk_count_.data() + static_cast<std::size_t>(t) * nc;
      std::fill(count, count + nc, 0u);
      for (std::size_t i = chunk_lo(t); i < chunk_lo(t + 1); ++i) ++count[cell_of_[i]];
    }
    // Exclusive offsets: cell by cell, chunk by chunk within a cell.
    std::uint32_t next = static_cast<std::uint32_t>(lo);
    for (std::size_t r = 0; r < nc; ++r) {
      start[r] = next;
      for (int t = 0; t < chunks; ++t) {
        std::uint32_t& c = chunk_count_[static_cast<std::size_t>(t) * nc + r];
        const std::uint32_t k = c;
        c = next;
        next += k;
      }
    }
    start[nc] = next;
#pragma omp parallel for schedule(static, 1) num_threads(chunks) if (chunks > 1)
    for (int t = 0; t < chunks; ++t) {
      std::uint32_t* offset = chunk_count_.data() + static_cast<std::size_t>(t) * nc;
      for (std::size_t i = chunk_lo(t); i < chunk_lo(t + 1); ++i)
        perm_[offset[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }
    const auto id = ps.id();
    const long lnc = static_cast<long>(nc);
#pragma omp parallel for schedule(static, 256) if (chunks > 1)
    for (long lr = 0; lr < lnc; ++lr) {
      const auto r = static_cast<std::size_t>(lr);
      auto* b = perm_.data() + start[r];
      auto* e = perm_.data() + start[r + 1];
      for (auto* i = b + 1; i < e; ++i)  // insertion sort: cells hold a handful of particles
        for (auto* j = i; j > b && id[*(j - 1)] > id[*j]; --j) std::swap(*(j - 1), *j);
    }
  }
  static constexpr int kMaxChunks = 64;

  Grid<D> grid_;
  std::vector<std::uint32_t> linear_of_rank_, rank_of_linear_;
  std::vector<std::uint32_t> owned_start_, halo_start_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> perm_;
  std::vector<std::uint32_t> chunk_count_;  // per chunk and cell: counts, then offsets
};

}  // namespace reefsph
