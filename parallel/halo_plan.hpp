/// \file halo_plan.hpp
/// Which particles a slab sends to its two neighbours and where the ones it
/// receives go: the plan of a halo exchange, free of MPI (the MpiDomain moves
/// the buffers; tests exercise the plan on plain particle sets).
///
/// Vocabulary, per side (0: the lower neighbour, rank - 1; 1: the upper,
/// rank + 1):
///   - an *export* is an owned particle of this rank that the neighbour needs
///     as a halo copy (it lies in the slab's edge column on that side); the
///     plan keeps its index in this rank's particle set;
///   - an *import* is a halo slot of this rank, filled from that neighbour's
///     exports in the order the neighbour sends them. Side 0's imports come
///     first, then side 1's, right after the owned particles.
/// When the particle set is permuted (the cell sort), reorder() moves every
/// index with it, so the plan stays valid without being rebuilt.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/particles/particles.hpp"

namespace reefsph {

class HaloPlan {
 public:
  /// Forget every export and import.
  void clear();
  /// Owned particle i is exported to side s.
  void add_export(int side, std::uint32_t i) { export_[side].push_back(i); }
  /// The halo slots: n_lower imports from side 0, then n_upper from side 1,
  /// in slots first, first + 1, ...
  void set_imports(std::size_t first, int n_lower, int n_upper);

  std::size_t exports(int side) const { return export_[side].size(); }
  int imports(int side) const { return import_n_[side]; }
  std::size_t halo() const { return import_pos_.size(); }
  std::span<const std::uint32_t> export_indices(int side) const { return export_[side]; }

  /// The particle set was permuted: new[i] = old[perm[i]].
  void reorder(std::span<const std::uint32_t> perm);

  /// buf[k nf + f] = column fields[f] of export k of side s (nf fields).
  void gather(const ParticleSet<2>& ps, std::span<const int> fields, int side, std::vector<double>& buf) const;
  /// The inverse on the receiving side: column fields[f] of import q of side
  /// s = buf[q nf + f].
  void scatter(ParticleSet<2>& ps, std::span<const int> fields, int side, std::span<const double> buf) const;
  /// Whole particles (ParticleSet::pack, packed_width() doubles each).
  void gather_packed(const ParticleSet<2>& ps, int side, std::vector<double>& buf) const;
  void scatter_packed(ParticleSet<2>& ps, int side, std::span<const double> buf) const;

 private:
  /// Slot of import q of side s.
  std::size_t slot(int side, int q) const {
    return import_pos_[static_cast<std::size_t>(side == 0 ? q : import_n_[0] + q)];
  }
  std::vector<std::uint32_t> export_[2];
  std::vector<std::uint32_t> import_pos_;  // halo slots, side 0's imports first
  int import_n_[2] = {0, 0};
  std::vector<std::uint32_t> inverse_;  // scratch of reorder()
};

}  // namespace reefsph
