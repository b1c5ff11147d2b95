/// \file mpi_domain.hpp
/// The Domain over MPI: a slab decomposition along x at cell-column
/// granularity, with halo exchange, migration and dynamic load balancing.
///
/// Words used here:
/// - a slab is the range of cell columns [start[k], start[k+1]) rank k owns;
///   every rank holds the same cell grid and the same fixed geometry;
/// - export: an owned particle in a slab's first or last column, copied to
///   the neighbouring rank as part of its halo (the cells are 2h wide, so one
///   column is one kernel support); import: such a copy received;
/// - migration: an owned particle whose column belongs to another rank is
///   sent there and removed here: to a neighbour between rebalances (a
///   particle moves less than a column per step), to any rank after one (a
///   rebalance may move a boundary by several columns).
///
/// The halo plan (export indices per neighbour, import positions) is built by
/// exchange() and follows the cell sort through reordered(); refresh_halo()
/// gathers the requested fields at the export indices and scatters them at
/// the import positions. Because a cell is either wholly owned or wholly halo
/// on a rank and the cell sort orders each cell by global id, every pair loop
/// visits a particle's neighbours in the same order on any decomposition,
/// and the results are the same bit for bit.
#pragma once

#include <mpi.h>

#include <chrono>
#include <string>
#include <vector>

#include "core/run/domain.hpp"
#include "core/scene/scene.hpp"
#include "parallel/halo_plan.hpp"

namespace reefsph {

/// One load-balance check: the owned-particle imbalance (max/mean over
/// ranks) before it, the imbalance of the measured compute time since the
/// previous check, and whether the slab boundaries moved.
struct BalanceRecord {
  std::string phase = "run";     // "settle" or "run"
  long step = 0;                 // the phase's step count
  double imbalance = 1.0;        // max/mean owned particles, before any move
  double imbalance_after = 1.0;  // the same, for the boundaries in force after the check
  double work_imbalance = 1.0;   // max/mean compute seconds since the previous check
  long max_particles = 0;
  double mean_particles = 0.0;
  bool moved = false;
};

class MpiDomain final : public Domain {
 public:
  MpiDomain(MPI_Comm comm, const ParallelParams& params);
  ~MpiDomain() override;
  MpiDomain(const MpiDomain&) = delete;
  MpiDomain& operator=(const MpiDomain&) = delete;

  void decompose(const Grid<2>& grid, ParticleSet<2>& ps) override;
  void exchange(ParticleSet<2>& ps) override;
  void reordered(std::span<const std::uint32_t> perm) override;
  void refresh_halo(ParticleSet<2>& ps, std::span<const int> fields) override;
  bool rebalance(const ParticleSet<2>& ps, long step) override;
  bool owns_column(int column) const override { return column >= first_ && column < last_; }
  void sum(std::span<double> values) override;
  double sum(double local) override;
  double max(double local) override;
  long sum(long local) override;
  std::string first_text(const std::string& local) override;
  void barrier() override;
  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  Report summary() override;
  /// balance.csv: one row per load-balance check, the first the initial split.
  std::vector<std::pair<std::string, std::string>> records() const override;
  void set_phase(const std::string& phase, long step) override {
    phase_ = phase;
    phase_step_ = step;
  }
  /// The load-balance checks so far.
  std::span<const BalanceRecord> balance_log() const { return log_; }

  MPI_Comm comm() const { return comm_; }
  /// Slab starts, one per rank and the end (cell column indices).
  std::span<const int> slab_starts() const { return start_; }
  /// Particles this rank sent to lower / higher ranks so far.
  long migrated_down() const { return migrated_down_; }
  long migrated_up() const { return migrated_up_; }
  /// Seconds spent in this rank's MPI calls (including waiting) so far.
  double comm_seconds() const { return comm_s_; }

 private:
  using Clock = std::chrono::steady_clock;
  /// Times an MPI call into comm_s_.
  class CommTimer {
   public:
    explicit CommTimer(MpiDomain& d) : d_(d), t0_(Clock::now()) {}
    ~CommTimer() { d_.comm_s_ += std::chrono::duration<double>(Clock::now() - t0_).count(); }
    CommTimer(const CommTimer&) = delete;
    CommTimer& operator=(const CommTimer&) = delete;

   private:
    MpiDomain& d_;
    Clock::time_point t0_;
  };

  int column_of(double x) const { return grid_.coord(0, x); }
  /// Swap one count with each neighbour: recv[s] is what neighbour s sent.
  void swap_counts(const int send[2], int recv[2], int tag);
  /// Send send_n[s] items of `type` from send[s] to neighbour s while
  /// receiving recv_n[s] from it into recv[s], both sides at once.
  void swap_data(const double* const send[2], const int send_n[2], double* const recv[2], const int recv_n[2],
                 MPI_Datatype type, int tag);
  void set_slabs(std::vector<int> starts);
  void migrate(ParticleSet<2>& ps);
  void build_halo(ParticleSet<2>& ps);
  /// Owned particles per cell column, summed over ranks.
  void column_counts(const ParticleSet<2>& ps, std::vector<long>& out);

  MPI_Comm comm_;
  /// One packed particle of `width` doubles (ParticleSet::packed_width(),
  /// which depends on the scheme), made on first use.
  MPI_Datatype particle_type(int width);
  MPI_Datatype particle_ = MPI_DATATYPE_NULL;
  int particle_width_ = 0;
  ParallelParams params_;
  int rank_ = 0, size_ = 1;
  int nb_[2] = {MPI_PROC_NULL, MPI_PROC_NULL};  // neighbours: [0] rank - 1, [1] rank + 1 (MPI_PROC_NULL at the ends)
  Grid<2> grid_;
  std::vector<int> start_;        // slab starts, size_ + 1
  std::vector<int> owner_;        // rank of every cell column
  int first_ = 0, last_ = 0;      // this rank's slab
  bool boundaries_moved_ = true;  // since the last migration: particles may go to any rank

  // Migration buffers (grow as needed, never shrink).
  std::vector<int> dest_;
  std::vector<int> send_count_, recv_count_, send_displ_, recv_displ_, fill_;
  std::vector<double> send_buf_, recv_buf_;
  HaloPlan plan_;  // side 0 is the lower neighbour (rank - 1), side 1 the upper
  std::vector<double> halo_send_[2], halo_recv_[2];
  // Load balance.
  std::vector<long> counts_, counts_local_, timed_cost_;
  std::vector<double> work_all_;
  std::vector<BalanceRecord> log_;
  std::string phase_ = "run";  // what set_phase() said last
  long phase_step_ = 0;
  Clock::time_point last_check_ = Clock::now();
  double comm_at_last_check_ = 0.0;

  long migrated_down_ = 0, migrated_up_ = 0;
  double comm_s_ = 0.0;
};

}  // namespace reefsph
