/// \file checkpoint.cpp
#include "parallel/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallel/h5_util.hpp"

namespace reefsph {

namespace {

using h5::check;
using h5::hold;
using PS = ParticleSet<2>;

// Format 2 holds the carried columns the scheme uses; format 1 held the
// rates and the scratch column too, and the half-step columns of every
// scheme (a reader of either skips what it does not need).
constexpr const char* kFormat = "reefsph checkpoint 2";
constexpr const char* kFormat1 = "reefsph checkpoint 1";
constexpr const char* kColumns[] = {
    "x", "y", "vx", "vy", "rho", "p", "m", "vx_half", "vy_half", "rho_half", "grad_rho_x_lagged", "grad_rho_y_lagged"};
static_assert(std::size(kColumns) == PS::kNumCarried, "a name for every carried column");

void write_scalar(hid_t where, const char* name, hid_t type, const void* value, std::size_t n = 1) {
  const hsize_t dims[1] = {n};
  const H5Handle sp = hold(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr), H5Sclose, "H5Screate");
  const H5Handle a = hold(H5Acreate2(where, name, type, sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
  check(H5Awrite(a.get(), type, value), std::string("writing ") + name);
}

void read_scalar(hid_t where, const char* name, hid_t type, void* value) {
  const H5Handle a = hold(H5Aopen(where, name, H5P_DEFAULT), H5Aclose, std::string("opening ") + name);
  check(H5Aread(a.get(), type, value), std::string("reading ") + name);
}

/// A whole dataset of `type`; `n` its number of values.
template <class T>
std::vector<T> read_all(hid_t file, const std::string& path, hid_t type) {
  const H5Handle ds = hold(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "opening " + path);
  const H5Handle sp = hold(H5Dget_space(ds.get()), H5Sclose, "H5Dget_space");
  const auto n = H5Sget_simple_extent_npoints(sp.get());
  if (n < 0) throw std::runtime_error("HDF5: " + path + ": no extent");
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading " + path);
  return v;
}

Checkpoint read_one(const std::filesystem::path& path) {
  Checkpoint ck;
  ck.file = path;
  const std::string p = path.string();
  const H5Handle file = hold(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "opening " + p);
  const std::string format = h5::read_string_attribute(file.get(), "format");
  if (format != kFormat && format != kFormat1)
    throw std::runtime_error("format '" + format + "': not a reefsph checkpoint this version reads (formats 1 and 2)");
  const auto id = read_all<std::uint64_t>(file.get(), "/particles/id", H5T_NATIVE_UINT64);
  PS& ps = ck.state.particles;
  ColumnUse use;  // the optional carried columns as the file has them; the step-local ones none
  use.half_step = H5Lexists(file.get(), "/particles/vx_half", H5P_DEFAULT) > 0;
  use.lagged_gradient = H5Lexists(file.get(), "/particles/grad_rho_x_lagged", H5P_DEFAULT) > 0;
  use.scratch = use.regularisation = use.correction = false;
  ps.use_columns(use);
  ps.resize(id.size());
  ps.set_owned(id.size());
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (id[i] > std::numeric_limits<ParticleId>::max())
      throw std::runtime_error("/particles/id: " + std::to_string(id[i]) + " is past the ids a run can number");
    ps.id()[i] = static_cast<ParticleId>(id[i]);
  }
  for (int c = 0; c < PS::kNumCarried; ++c) {
    if (!ps.in_use(c)) continue;
    const auto col = read_all<double>(file.get(), std::string("/particles/") + kColumns[c], H5T_NATIVE_DOUBLE);
    if (col.size() != id.size()) throw std::runtime_error(std::string("/particles/") + kColumns[c] + ": wrong length");
    std::copy(col.begin(), col.end(), ps.col(c).begin());
  }
  const H5Handle st = hold(H5Gopen2(file.get(), "/state", H5P_DEFAULT), H5Gclose, "opening /state");
  SimState& s = ck.state;
  read_scalar(st.get(), "time", H5T_NATIVE_DOUBLE, &s.time);
  read_scalar(st.get(), "step", H5T_NATIVE_LONG, &s.step);
  std::array<double, 4> pd{};
  read_scalar(st.get(), "paddle", H5T_NATIVE_DOUBLE, pd.data());
  s.paddle = {pd[0], pd[1], pd[2], pd[3]};
  read_scalar(st.get(), "eta0_zero", H5T_NATIVE_DOUBLE, &s.eta0_zero);
  s.gauge_zero = read_all<double>(file.get(), "/state/gauge_zero", H5T_NATIVE_DOUBLE);
  ck.gauge_times = read_all<double>(file.get(), "/gauges/times", H5T_NATIVE_DOUBLE);
  const auto elevation = read_all<double>(file.get(), "/gauges/elevation", H5T_NATIVE_DOUBLE);
  long gauges = 0;
  read_scalar(file.get(), "gauges", H5T_NATIVE_LONG, &gauges);
  const std::size_t samples = ck.gauge_times.size();
  if (gauges < 0 || elevation.size() != samples * static_cast<std::size_t>(gauges))
    throw std::runtime_error("/gauges/elevation: wrong length");
  ck.gauge_records.assign(static_cast<std::size_t>(gauges), std::vector<double>(samples));
  for (std::size_t t = 0; t < samples; ++t)
    for (std::size_t g = 0; g < ck.gauge_records.size(); ++g)
      ck.gauge_records[g][t] = elevation[t * ck.gauge_records.size() + g];
  const auto meta = read_all<char>(file.get(), "/meta", H5T_NATIVE_CHAR);
  ck.meta.assign(meta.begin(), meta.end());
  return ck;
}

}  // namespace

CheckpointWriter::CheckpointWriter(const std::filesystem::path& dir, MPI_Comm comm)
    : dir_(dir), access_(H5P_DEFAULT, nullptr), transfer_(H5P_DEFAULT, nullptr), comm_(comm) {
  h5::Access a = h5::access_for(comm_);
  access_ = std::move(a.file);
  transfer_ = std::move(a.transfer);
  rank_ = a.rank;
}

CheckpointWriter::~CheckpointWriter() = default;

void CheckpointWriter::write(const SimState& s, const std::string& local_meta, const std::vector<double>& times,
                             const std::vector<std::vector<double>>& records) {
  // The record is rank 0's (its clock readings differ from the others'):
  // every rank must create the same datasets, of the same sizes.
  std::string meta = local_meta;
  h5::broadcast_text(meta, comm_);
  const PS& ps = s.particles;
  const std::size_t n = ps.owned();
  const h5::Rows rows = h5::rows_of(n, comm_);
  // What only rank 0 writes: the same on every rank.
  const bool lead = rank_ == 0;
  auto lead_rows = [&](std::size_t count) { return std::pair{h5::Rows{count, 0}, lead ? count : std::size_t{0}}; };

  const auto tmp = dir_ / "checkpoint.h5.tmp";
  try {
    const std::string path = tmp.string();
    H5Handle file =
        hold(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access_.get()), H5Fclose, "creating " + path);
    h5::write_string_attribute(file.get(), "format", kFormat);
    const long gauges = static_cast<long>(records.size());
    write_scalar(file.get(), "gauges", H5T_NATIVE_LONG, &gauges);
    {
      const H5Handle g = hold(H5Gcreate2(file.get(), "/particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                              "creating /particles");
      // A float column (the lagged density gradient with single-precision
      // pairs) as float; the reader converts it to double, exactly.
      // The pressure and the mass without columns (eq. (10) of the density,
      // the uniform mass) as the columns would hold them, so that a file is
      // the same whichever way the run held them.
      for (int c = 0; c < PS::kNumCarried; ++c)
        if (ps.in_use(c) && ps.narrow(c))
          h5::write_rows(g.get(), kColumns[c], H5T_NATIVE_FLOAT, ps.fcol(c).data(), n, 1, rows, transfer_.get());
        else if (ps.in_use(c))
          h5::write_rows(g.get(), kColumns[c], H5T_NATIVE_DOUBLE, ps.data(c), n, 1, rows, transfer_.get());
        else if (c == PS::kP)
          h5::write_values(g.get(), kColumns[c], n, rows, transfer_.get(),
                           [&](std::size_t i) { return ps.pressure(i); });
        else if (c == PS::kM)
          h5::write_values(g.get(), kColumns[c], n, rows, transfer_.get(), [&](std::size_t i) { return ps.mass(i); });
      h5::write_ids(g.get(), ps.id().data(), n, rows, transfer_.get());
    }
    {
      const H5Handle g =
          hold(H5Gcreate2(file.get(), "/state", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating /state");
      write_scalar(g.get(), "time", H5T_NATIVE_DOUBLE, &s.time);
      write_scalar(g.get(), "step", H5T_NATIVE_LONG, &s.step);
      const std::array<double, 4> pd{s.paddle.x, s.paddle.v, s.paddle.eta_d, s.paddle.eta_0};
      write_scalar(g.get(), "paddle", H5T_NATIVE_DOUBLE, pd.data(), pd.size());
      write_scalar(g.get(), "eta0_zero", H5T_NATIVE_DOUBLE, &s.eta0_zero);
      const auto [r, k] = lead_rows(s.gauge_zero.size());
      h5::write_rows(g.get(), "gauge_zero", H5T_NATIVE_DOUBLE, s.gauge_zero.data(), k, 1, r, transfer_.get());
    }
    {
      const H5Handle g =
          hold(H5Gcreate2(file.get(), "/gauges", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating /gauges");
      const auto [r, k] = lead_rows(times.size());
      h5::write_rows(g.get(), "times", H5T_NATIVE_DOUBLE, times.data(), k, 1, r, transfer_.get());
      std::vector<double> elevation(lead ? times.size() * records.size() : 0);
      if (lead)
        for (std::size_t t = 0; t < times.size(); ++t)
          for (std::size_t i = 0; i < records.size(); ++i) elevation[t * records.size() + i] = records[i].at(t);
      const std::size_t cols = std::max<std::size_t>(records.size(), 1);
      h5::write_rows(g.get(), "elevation", H5T_NATIVE_DOUBLE, elevation.data(), records.empty() ? 0 : k, cols,
                     records.empty() ? h5::Rows{0, 0} : r, transfer_.get());
    }
    const auto [r, k] = lead_rows(meta.size());
    h5::write_rows(file.get(), "meta", H5T_NATIVE_CHAR, meta.data(), k, 1, r, transfer_.get());
    check(file.close(), "closing " + path);
  } catch (const std::exception& e) {
    // A full disk or an unwritable folder: the last complete checkpoint
    // stays as it was, and no half-written temporary is left beside it.
    std::error_code ec;
    if (lead) std::filesystem::remove(tmp, ec);
    throw std::runtime_error(std::string("writing the checkpoint ") + tmp.string() + ": " + e.what() +
                             " (the previous checkpoint is kept)");
  }
  if (comm_ != MPI_COMM_NULL) MPI_Barrier(comm_);
  if (lead) {
    // On disk before the rename, so that the name never points at a file a
    // power loss could leave half-written.
    if (const int fd = ::open(tmp.c_str(), O_RDONLY); fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
    const auto latest = dir_ / "checkpoint.h5";
    if (std::filesystem::exists(latest)) std::filesystem::rename(latest, dir_ / "checkpoint.prev.h5");
    std::filesystem::rename(tmp, latest);
  }
  if (comm_ != MPI_COMM_NULL) MPI_Barrier(comm_);
}

std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& dir, std::string& why) {
  why.clear();
  // The reasons are collected here; HDF5's own error stack would only repeat
  // them on stderr.
  const h5::QuietErrors quiet;
  std::optional<Checkpoint> found;
  for (const char* name : {"checkpoint.h5", "checkpoint.prev.h5"}) {
    const auto path = dir / name;
    if (!std::filesystem::exists(path)) {
      why += (why.empty() ? "" : "; ") + path.string() + ": not there";
      continue;
    }
    try {
      found = read_one(path);
      break;
    } catch (const std::exception& e) {
      why += (why.empty() ? "" : "; ") + path.string() + ": " + e.what();
    }
  }
  return found;
}

}  // namespace reefsph
