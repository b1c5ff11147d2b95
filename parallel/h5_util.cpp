/// \file h5_util.cpp
#include "parallel/h5_util.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

namespace reefsph::h5 {

void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

H5Handle hold(hid_t id, herr_t (*closer)(hid_t), const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return H5Handle(id, closer);
}

Access access_for(MPI_Comm comm) {
  Access a{H5Handle(H5P_DEFAULT, nullptr), H5Handle(H5P_DEFAULT, nullptr), 0};
  if (comm == MPI_COMM_NULL) return a;
  MPI_Comm_rank(comm, &a.rank);
  a.file = hold(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate");
  check(H5Pset_fapl_mpio(a.file.get(), comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  a.transfer = hold(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "H5Pcreate");
  check(H5Pset_dxpl_mpio(a.transfer.get(), H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  return a;
}

Rows rows_of(std::size_t n, MPI_Comm comm) {
  if (comm == MPI_COMM_NULL) return {n, 0, n};
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  unsigned long local = n, before = 0, all = 0, most = 0;
  MPI_Exscan(&local, &before, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm);
  MPI_Allreduce(&local, &all, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm);
  MPI_Allreduce(&local, &most, 1, MPI_UNSIGNED_LONG, MPI_MAX, comm);
  return {all, rank == 0 ? 0 : before, most};  // MPI_Exscan leaves rank 0's result undefined
}

namespace {

/// A dataset of `total` rows of `cols` values (1: a vector) and its file
/// space, which each write selects its rows in.
struct RowsDataset {
  H5Handle space, ds;
  int rank;
};

RowsDataset create_rows(hid_t where, const std::string& name, hid_t type, unsigned long long total, std::size_t cols) {
  const int rank = cols == 1 ? 1 : 2;
  hsize_t dims[2] = {total, cols};
  H5Handle space = hold(H5Screate_simple(rank, dims, nullptr), H5Sclose, "H5Screate_simple");
  H5Handle ds = hold(H5Dcreate2(where, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, "creating dataset " + name);
  return {std::move(space), std::move(ds), rank};
}

/// Rows [first, first + count) of `d` from `data`; with count 0 an empty
/// selection, so that a rank without rows still takes part in the
/// collective write.
void write_slab(const RowsDataset& d, const std::string& name, hid_t type, unsigned long long first, std::size_t count,
                std::size_t cols, hid_t transfer, const void* data) {
  hsize_t start[2] = {first, 0}, size[2] = {count, cols};
  const H5Handle mem_space = hold(H5Screate_simple(d.rank, size, nullptr), H5Sclose, "H5Screate_simple");
  if (count > 0) {
    check(H5Sselect_hyperslab(d.space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr), "H5Sselect_hyperslab");
  } else {
    H5Sselect_none(d.space.get());
    H5Sselect_none(mem_space.get());
  }
  check(H5Dwrite(d.ds.get(), type, mem_space.get(), d.space.get(), transfer, data), "H5Dwrite " + name);
}

}  // namespace

void write_rows(hid_t where, const std::string& name, hid_t type, const void* data, std::size_t n, std::size_t cols,
                const Rows& rows, hid_t transfer) {
  const RowsDataset d = create_rows(where, name, type, rows.total, cols);
  if (rows.total > 0) write_slab(d, name, type, rows.offset, n, cols, transfer, data);
}

void write_rows_chunked(hid_t where, const std::string& name, hid_t type, std::size_t n, std::size_t cols,
                        const Rows& rows, hid_t transfer, const RowFiller& fill, std::size_t chunk_rows) {
  if (chunk_rows == 0) throw std::invalid_argument("write_rows_chunked: chunk_rows must be positive");
  const RowsDataset d = create_rows(where, name, type, rows.total, cols);
  std::vector<unsigned char> buf(std::min(n, chunk_rows) * H5Tget_size(type) * cols + 1);  // +1: data() never null
  const unsigned long long writes = (rows.most + chunk_rows - 1) / chunk_rows;
  for (unsigned long long w = 0; w < writes; ++w) {
    const std::size_t first = static_cast<std::size_t>(w) * chunk_rows;
    const std::size_t count = first < n ? std::min(chunk_rows, n - first) : 0;
    if (count > 0) fill(first, count, buf.data());
    write_slab(d, name, type, rows.offset + first, count, cols, transfer, buf.data());
  }
}

void write_ids(hid_t where, const std::uint32_t* ids, std::size_t n, const Rows& rows, hid_t transfer) {
  write_rows_chunked(where, "id", H5T_NATIVE_UINT64, n, 1, rows, transfer,
                     [&](std::size_t first, std::size_t count, void* out) {
                       auto* o = static_cast<std::uint64_t*>(out);
                       for (std::size_t i = 0; i < count; ++i) o[i] = ids[first + i];
                     });
}

void write_string_attribute(hid_t where, const std::string& name, const std::string& text) {
  const H5Handle type = hold(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  check(H5Tset_size(type.get(), text.empty() ? 1 : text.size()), "H5Tset_size");
  const H5Handle sp = hold(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  const H5Handle a = hold(H5Acreate2(where, name.c_str(), type.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                          "creating " + name);
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Awrite(a.get(), type.get(), padded.data()), "writing " + name);
}

std::string read_string_attribute(hid_t where, const std::string& name) {
  const H5Handle a = hold(H5Aopen(where, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  const H5Handle type = hold(H5Aget_type(a.get()), H5Tclose, "H5Aget_type");
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw std::runtime_error("HDF5: attribute " + name + " is not a fixed-length string");
  const std::size_t size = H5Tget_size(type.get());
  std::vector<char> buf(size + 1, '\0');
  check(H5Aread(a.get(), type.get(), buf.data()), "reading " + name);
  return std::string(buf.data());
}

void broadcast_text(std::string& text, MPI_Comm comm) {
  if (comm == MPI_COMM_NULL) return;
  unsigned long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, 0, comm);
  text.resize(size);
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, comm);
}

}  // namespace reefsph::h5
