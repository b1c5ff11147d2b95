/// \file mpi_domain.cpp
#include "parallel/mpi_domain.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "parallel/slabs.hpp"

namespace reefsph {

namespace {
constexpr int kTagCount = 11, kTagHalo = 12, kTagField = 13, kTagMigrate = 14;

void check(int err, const char* what) {
  if (err != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

/// max / mean of per-rank values (1 when the mean is 0).
template <class T>
double imbalance_of(const std::vector<T>& v) {
  if (v.empty()) return 1.0;
  double sum = 0.0, mx = 0.0;
  for (const T x : v) {
    sum += static_cast<double>(x);
    mx = std::max(mx, static_cast<double>(x));
  }
  const double mean = sum / static_cast<double>(v.size());
  return mean > 0.0 ? mx / mean : 1.0;
}
}  // namespace

MpiDomain::MpiDomain(MPI_Comm comm, const ParallelParams& params) : comm_(comm), params_(params) {
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  nb_[0] = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
  nb_[1] = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
  send_count_.assign(static_cast<std::size_t>(size_), 0);
  recv_count_ = send_displ_ = recv_displ_ = fill_ = send_count_;
  work_all_.assign(static_cast<std::size_t>(size_), 0.0);
}

MpiDomain::~MpiDomain() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && particle_ != MPI_DATATYPE_NULL) MPI_Type_free(&particle_);
}

MPI_Datatype MpiDomain::particle_type(int width) {
  if (width != particle_width_) {
    if (particle_ != MPI_DATATYPE_NULL) MPI_Type_free(&particle_);
    check(MPI_Type_contiguous(width, MPI_DOUBLE, &particle_), "MPI_Type_contiguous");
    check(MPI_Type_commit(&particle_), "MPI_Type_commit");
    particle_width_ = width;
  }
  return particle_;
}

void MpiDomain::set_slabs(std::vector<int> starts) {
  start_ = std::move(starts);
  owner_.assign(static_cast<std::size_t>(grid_.n[0]), 0);
  for (int k = 0; k < size_; ++k)
    for (int c = start_[static_cast<std::size_t>(k)]; c < start_[static_cast<std::size_t>(k) + 1]; ++c)
      owner_[static_cast<std::size_t>(c)] = k;
  first_ = start_[static_cast<std::size_t>(rank_)];
  last_ = start_[static_cast<std::size_t>(rank_) + 1];
  boundaries_moved_ = true;
}

void MpiDomain::swap_counts(const int send[2], int recv[2], int tag) {
  recv[0] = recv[1] = 0;  // no neighbour: nothing arrives
  // What goes down arrives at the lower rank from above, and back.
  check(MPI_Sendrecv(&send[0], 1, MPI_INT, nb_[0], tag, &recv[1], 1, MPI_INT, nb_[1], tag, comm_, MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
  check(MPI_Sendrecv(&send[1], 1, MPI_INT, nb_[1], tag, &recv[0], 1, MPI_INT, nb_[0], tag, comm_, MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
}

void MpiDomain::swap_data(const double* const send[2], const int send_n[2], double* const recv[2], const int recv_n[2],
                          MPI_Datatype type, int tag) {
  MPI_Request req[4];
  for (int s = 0; s < 2; ++s) {
    check(MPI_Irecv(recv[s], recv_n[s], type, nb_[s], tag, comm_, &req[s]), "MPI_Irecv");
    check(MPI_Isend(send[s], send_n[s], type, nb_[s], tag, comm_, &req[2 + s]), "MPI_Isend");
  }
  check(MPI_Waitall(4, req, MPI_STATUSES_IGNORE), "MPI_Waitall");
}

void MpiDomain::decompose(const Grid<2>& grid, ParticleSet<2>& ps) {
  grid_ = grid;
  const int ncol = grid.n[0];
  if (ncol < size_)
    throw std::invalid_argument("the cell grid is " + std::to_string(ncol) + " columns wide: too few for " +
                                std::to_string(size_) + " ranks");
  counts_.assign(static_cast<std::size_t>(ncol), 0);
  counts_local_ = counts_;
  // Every rank holds the same initial particles: the same counts, the same slabs.
  for (std::size_t i = 0; i < ps.size(); ++i) ++counts_[static_cast<std::size_t>(column_of(ps.x(0)[i]))];
  if (params_.initial == InitialSlabs::equal_width) {
    // Deliberately blind to where the particles are (to exercise the balancer).
    const std::vector<long> flat(static_cast<std::size_t>(ncol), 0L);
    set_slabs(balanced_slabs(flat, size_));
  } else {
    set_slabs(balanced_slabs(counts_, size_));
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (owns_column(column_of(ps.x(0)[i]))) ps.copy(i, kept++);
  ps.resize(kept);
  ps.set_owned(kept);
  const auto loads = slab_loads(counts_, start_);
  BalanceRecord r;
  r.phase = phase_;
  r.step = phase_step_;
  r.imbalance = r.imbalance_after = imbalance_of(loads);
  r.max_particles = *std::max_element(loads.begin(), loads.end());
  r.mean_particles = static_cast<double>(std::accumulate(loads.begin(), loads.end(), 0L)) / size_;
  log_.push_back(r);
  last_check_ = Clock::now();
}

void MpiDomain::exchange(ParticleSet<2>& ps) {
  migrate(ps);
  build_halo(ps);
}

void MpiDomain::migrate(ParticleSet<2>& ps) {
  const int width = ps.packed_width();
  const MPI_Datatype particle = particle_type(width);
  const std::size_t n = ps.owned();
  ps.resize(n);  // the halo is rebuilt below
  std::fill(send_count_.begin(), send_count_.end(), 0);
  dest_.resize(n);
  const auto x = ps.x(0);
  for (std::size_t i = 0; i < n; ++i) {
    const int o = owner_[static_cast<std::size_t>(column_of(x[i]))];
    dest_[i] = o;
    if (o != rank_) ++send_count_[static_cast<std::size_t>(o)];
  }
  int total_send = 0;
  for (int k = 0; k < size_; ++k) {
    send_displ_[static_cast<std::size_t>(k)] = total_send;
    total_send += send_count_[static_cast<std::size_t>(k)];
    if (k < rank_) migrated_down_ += send_count_[static_cast<std::size_t>(k)];
    if (k > rank_) migrated_up_ += send_count_[static_cast<std::size_t>(k)];
  }
  send_buf_.resize(static_cast<std::size_t>(total_send) * width);
  fill_ = send_displ_;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int o = dest_[i];
    if (o == rank_) {
      if (kept != i) ps.copy(i, kept);
      ++kept;
    } else {
      ps.pack(i, send_buf_.data() + static_cast<std::size_t>(fill_[static_cast<std::size_t>(o)]++) * width);
    }
  }
  int total_recv = 0;
  // A particle moves less than a cell column per step (|v| dt < c0 dt <
  // 2h), so unless the boundaries just moved it can only go to a neighbour:
  // two point-to-point exchanges instead of an all-to-all (whose cost grows
  // with the rank count). One cheap reduction confirms it.
  bool general = boundaries_moved_;
  if (!general) {
    int far = 0, any_far = 0;
    for (int k = 0; k < size_; ++k)
      if (send_count_[static_cast<std::size_t>(k)] > 0 && (k < rank_ - 1 || k > rank_ + 1)) far = 1;
    CommTimer t(*this);
    check(MPI_Allreduce(&far, &any_far, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce");
    general = any_far != 0;
  }
  boundaries_moved_ = false;
  if (!general) {
    CommTimer t(*this);
    int send_n[2] = {0, 0}, recv_n[2] = {0, 0};
    const double* send[2] = {send_buf_.data(), send_buf_.data()};
    for (int s = 0; s < 2; ++s)
      if (nb_[s] != MPI_PROC_NULL) {
        send_n[s] = send_count_[static_cast<std::size_t>(nb_[s])];
        send[s] += static_cast<std::size_t>(send_displ_[static_cast<std::size_t>(nb_[s])]) * width;
      }
    swap_counts(send_n, recv_n, kTagMigrate);
    total_recv = recv_n[0] + recv_n[1];
    recv_buf_.resize(static_cast<std::size_t>(total_recv) * width);
    double* const recv[2] = {recv_buf_.data(), recv_buf_.data() + static_cast<std::size_t>(recv_n[0]) * width};
    swap_data(send, send_n, recv, recv_n, particle, kTagMigrate);
  } else {
    CommTimer t(*this);
    check(MPI_Alltoall(send_count_.data(), 1, MPI_INT, recv_count_.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
    for (int k = 0; k < size_; ++k) {
      recv_displ_[static_cast<std::size_t>(k)] = total_recv;
      total_recv += recv_count_[static_cast<std::size_t>(k)];
    }
    recv_buf_.resize(static_cast<std::size_t>(total_recv) * width);
    check(MPI_Alltoallv(send_buf_.data(), send_count_.data(), send_displ_.data(), particle, recv_buf_.data(),
                        recv_count_.data(), recv_displ_.data(), particle, comm_),
          "MPI_Alltoallv");
  }
  ps.resize(kept + static_cast<std::size_t>(total_recv));
  for (int k = 0; k < total_recv; ++k)
    ps.unpack(kept + static_cast<std::size_t>(k), recv_buf_.data() + static_cast<std::size_t>(k) * width);
  ps.set_owned(kept + static_cast<std::size_t>(total_recv));
}

void MpiDomain::build_halo(ParticleSet<2>& ps) {
  const int width = ps.packed_width();
  const MPI_Datatype particle = particle_type(width);
  const std::size_t n = ps.owned();
  plan_.clear();
  const auto x = ps.x(0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = column_of(x[i]);
    if (nb_[0] != MPI_PROC_NULL && c == first_) plan_.add_export(0, static_cast<std::uint32_t>(i));
    if (nb_[1] != MPI_PROC_NULL && c == last_ - 1) plan_.add_export(1, static_cast<std::uint32_t>(i));
  }
  for (int s = 0; s < 2; ++s) plan_.gather_packed(ps, s, halo_send_[s]);
  int import_n[2];
  {
    CommTimer t(*this);
    const int send_n[2] = {static_cast<int>(plan_.exports(0)), static_cast<int>(plan_.exports(1))};
    swap_counts(send_n, import_n, kTagCount);
    for (int s = 0; s < 2; ++s) halo_recv_[s].resize(static_cast<std::size_t>(import_n[s]) * width);
    const double* const send[2] = {halo_send_[0].data(), halo_send_[1].data()};
    double* const recv[2] = {halo_recv_[0].data(), halo_recv_[1].data()};
    swap_data(send, send_n, recv, import_n, particle, kTagHalo);
  }
  plan_.set_imports(n, import_n[0], import_n[1]);
  ps.resize(n + plan_.halo());
  for (int s = 0; s < 2; ++s) plan_.scatter_packed(ps, s, halo_recv_[s]);
  ps.set_owned(n);
}

void MpiDomain::reordered(std::span<const std::uint32_t> perm) { plan_.reorder(perm); }

void MpiDomain::refresh_halo(ParticleSet<2>& ps, std::span<const int> fields) {
  const int w = static_cast<int>(fields.size());
  for (int s = 0; s < 2; ++s) {
    plan_.gather(ps, fields, s, halo_send_[s]);
    halo_recv_[s].resize(static_cast<std::size_t>(plan_.imports(s) * w));
  }
  {
    CommTimer t(*this);
    const int send_n[2] = {static_cast<int>(plan_.exports(0)) * w, static_cast<int>(plan_.exports(1)) * w};
    const int recv_n[2] = {plan_.imports(0) * w, plan_.imports(1) * w};
    const double* const send[2] = {halo_send_[0].data(), halo_send_[1].data()};
    double* const recv[2] = {halo_recv_[0].data(), halo_recv_[1].data()};
    swap_data(send, send_n, recv, recv_n, MPI_DOUBLE, kTagField);
  }
  for (int s = 0; s < 2; ++s) plan_.scatter(ps, fields, s, halo_recv_[s]);
}

void MpiDomain::column_counts(const ParticleSet<2>& ps, std::vector<long>& out) {
  std::fill(counts_local_.begin(), counts_local_.end(), 0L);
  const auto x = ps.x(0);
  for (std::size_t i = 0; i < ps.owned(); ++i) ++counts_local_[static_cast<std::size_t>(column_of(x[i]))];
  out.resize(counts_local_.size());
  CommTimer t(*this);
  check(MPI_Allreduce(counts_local_.data(), out.data(), static_cast<int>(out.size()), MPI_LONG, MPI_SUM, comm_),
        "MPI_Allreduce");
}

bool MpiDomain::rebalance(const ParticleSet<2>& ps, long step) {
  // Compute seconds since the last check: wall time less time in MPI calls.
  const auto now = Clock::now();
  const double work = std::chrono::duration<double>(now - last_check_).count() - (comm_s_ - comm_at_last_check_);
  {
    CommTimer t(*this);
    check(MPI_Allgather(&work, 1, MPI_DOUBLE, work_all_.data(), 1, MPI_DOUBLE, comm_), "MPI_Allgather");
  }
  // Costs are the owned particles of each column: the same on every rank, so
  // every rank takes the same decision.
  column_counts(ps, counts_);
  const auto loads = slab_loads(counts_, start_);
  BalanceRecord r;
  r.phase = phase_;
  r.step = step;
  r.imbalance = r.imbalance_after = imbalance_of(loads);
  r.work_imbalance = imbalance_of(work_all_);
  r.max_particles = *std::max_element(loads.begin(), loads.end());
  r.mean_particles = static_cast<double>(std::accumulate(loads.begin(), loads.end(), 0L)) / size_;
  // What is balanced: the particles, or the measured time (each column
  // costs its particles times its rank's compute seconds per particle, in
  // nanoseconds). Every rank has the same counts and times: the same split.
  const bool timed = params_.balance == BalanceBy::time;
  if (timed) {
    timed_cost_.resize(counts_.size());
    for (std::size_t c = 0; c < counts_.size(); ++c) {
      const auto k = static_cast<std::size_t>(owner_[c]);
      const double per = loads[k] > 0 ? work_all_[k] / static_cast<double>(loads[k]) : 0.0;
      timed_cost_[c] = std::llround(static_cast<double>(counts_[c]) * per * 1e9);
    }
  }
  const auto& cost = timed ? timed_cost_ : counts_;
  if ((timed ? r.work_imbalance : r.imbalance) > params_.rebalance_tolerance) {
    auto next = balanced_slabs(cost, size_);
    const auto now_cost = slab_loads(cost, start_), next_cost = slab_loads(cost, next);
    if (*std::max_element(next_cost.begin(), next_cost.end()) < *std::max_element(now_cost.begin(), now_cost.end())) {
      r.imbalance_after = imbalance_of(slab_loads(counts_, next));
      set_slabs(std::move(next));
      r.moved = true;
    }
  }
  log_.push_back(r);
  last_check_ = Clock::now();
  comm_at_last_check_ = comm_s_;
  return r.moved;
}

void MpiDomain::sum(std::span<double> values) {
  CommTimer t(*this);
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, comm_),
        "MPI_Allreduce");
}

double MpiDomain::sum(double local) {
  CommTimer t(*this);
  double g = 0.0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
  return g;
}

double MpiDomain::max(double local) {
  CommTimer t(*this);
  double g = 0.0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  return g;
}

long MpiDomain::sum(long local) {
  CommTimer t(*this);
  long g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_LONG, MPI_SUM, comm_), "MPI_Allreduce");
  return g;
}

std::string MpiDomain::first_text(const std::string& local) {
  CommTimer t(*this);
  const int mine = local.empty() ? size_ : rank_;
  int from = size_;
  check(MPI_Allreduce(&mine, &from, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
  if (from == size_) return {};
  int len = static_cast<int>(local.size());
  check(MPI_Bcast(&len, 1, MPI_INT, from, comm_), "MPI_Bcast");
  std::string text = rank_ == from ? local : std::string(static_cast<std::size_t>(len), ' ');
  check(MPI_Bcast(text.data(), len, MPI_CHAR, from, comm_), "MPI_Bcast");
  return text;
}

void MpiDomain::barrier() {
  CommTimer t(*this);
  check(MPI_Barrier(comm_), "MPI_Barrier");
}

Report MpiDomain::summary() {
  double worst = 1.0, worst_after = 1.0, worst_work = 1.0;
  long moves = 0;
  for (std::size_t i = 0; i < log_.size(); ++i) {
    worst = std::max(worst, log_[i].imbalance);
    worst_after = std::max(worst_after, log_[i].imbalance_after);
    if (i > 0) worst_work = std::max(worst_work, log_[i].work_imbalance);  // the first record is the set-up
    moves += log_[i].moved ? 1 : 0;
  }
  Report r;
  auto add = [&](const char* k, Value v) { r.values.emplace_back(k, std::move(v)); };
  add("decomposition", std::string("slabs along x, cell columns of 2h"));
  add("rebalance_interval", params_.rebalance_interval);
  add("rebalance_tolerance", params_.rebalance_tolerance);
  add("balance_checks", static_cast<long>(log_.empty() ? 0 : log_.size() - 1));
  add("rebalances", moves);
  add("max_imbalance", worst);
  add("max_imbalance_after_rebalance", worst_after);
  add("max_work_imbalance", worst_work);
  add("slab_starts", std::vector<long>(start_.begin(), start_.end()));
  add("migrated_to_lower_ranks", sum(migrated_down_));
  add("migrated_to_higher_ranks", sum(migrated_up_));
  add("max_comm_seconds", max(comm_s_));
  return r;
}

std::vector<std::pair<std::string, std::string>> MpiDomain::records() const {
  std::string text = "step,imbalance,imbalance_after,work_imbalance,max_particles,mean_particles,moved,phase\n";
  char line[160];
  for (const auto& r : log_) {
    std::snprintf(line, sizeof line, "%ld,%.6f,%.6f,%.6f,%ld,%.1f,%d,", r.step, r.imbalance, r.imbalance_after,
                  r.work_imbalance, r.max_particles, r.mean_particles, r.moved ? 1 : 0);
    text += line;
    text += r.phase + "\n";
  }
  return {{"balance.csv", text}};
}

}  // namespace reefsph
