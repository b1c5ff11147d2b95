/// \file h5_util.hpp
/// The few HDF5 calls the snapshot writer and the checkpoint share: failures
/// as exceptions naming the call, identifiers held by H5Handle (so every path
/// out of a write closes what it opened), and the writers of a block of rows
/// (from one array, or filled a chunk at a time) that every rank of a
/// parallel run calls collectively.
#pragma once

#include <hdf5.h>
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "parallel/h5_handle.hpp"

namespace reefsph::h5 {

static_assert(sizeof(hid_t) == sizeof(H5Handle::Id), "H5Handle holds a hid_t");

/// Throws std::runtime_error("HDF5: <what> failed") when e < 0.
void check(herr_t e, const std::string& what);
/// `id` held by a handle that closes it with `closer`; a negative id (the
/// call failed) throws, naming `what`.
H5Handle hold(hid_t id, herr_t (*closer)(hid_t), const std::string& what);

/// How the files of a run are opened: by every rank of `comm` through
/// MPI-IO with collective transfers, or (MPI_COMM_NULL) by one process with
/// HDF5's defaults (H5P_DEFAULT, held but not closed); `rank` in `comm`.
struct Access {
  H5Handle file, transfer;
  int rank = 0;
};
Access access_for(MPI_Comm comm);

/// Where this rank's rows go in a dataset written by every rank: `total`
/// rows in all, this rank's from `offset`; `most`: the most rows any one rank
/// holds.
struct Rows {
  unsigned long long total = 0, offset = 0, most = 0;
};

/// This rank's `n` rows after the lower ranks' (rank order), of all the
/// ranks' rows (collective); with MPI_COMM_NULL, {n, 0, n}.
Rows rows_of(std::size_t n, MPI_Comm comm);

/// Create dataset `name` in `where` of rows.total rows of `cols` values (1: a
/// vector) and write this rank's `n` rows from `data` at rows.offset. In a
/// parallel run every rank calls it (collective create and write, `transfer`
/// the collective transfer list), a rank without rows with an empty
/// selection.
void write_rows(hid_t where, const std::string& name, hid_t type, const void* data, std::size_t n, std::size_t cols,
                const Rows& rows, hid_t transfer);

/// The particles' ids (32 bits in memory) as the dataset "id" of 64-bit
/// unsigned integers, a chunk at a time (write_rows_chunked).
void write_ids(hid_t where, const std::uint32_t* ids, std::size_t n, const Rows& rows, hid_t transfer);

/// Writes rows [first, first + count) of this rank's rows, `cols` values of
/// the dataset's type each, to `out`.
using RowFiller = std::function<void(std::size_t first, std::size_t count, void* out)>;
/// Rows a chunked write passes at a time: 128 KiB of two doubles a row.
inline constexpr std::size_t kChunkRows = 8192;

/// As write_rows, for rows this rank does not hold as one array (columns to
/// interleave, values to compute): `fill` writes them into one buffer of at
/// most `chunk_rows` rows, written in turn, so that the memory a write takes
/// does not grow with the particles. Collective as write_rows: every rank
/// makes ceil(rows.most / chunk_rows) writes, a rank whose rows have run out
/// with an empty selection.
void write_rows_chunked(hid_t where, const std::string& name, hid_t type, std::size_t n, std::size_t cols,
                        const Rows& rows, hid_t transfer, const RowFiller& fill, std::size_t chunk_rows = kChunkRows);

/// As write_rows_chunked, for a vector of doubles whose row i is value(i)
/// (values worked out as they are written, not held in a column).
template <class Value>
void write_values(hid_t where, const std::string& name, std::size_t n, const Rows& rows, hid_t transfer,
                  Value&& value) {
  write_rows_chunked(where, name, H5T_NATIVE_DOUBLE, n, 1, rows, transfer,
                     [&](std::size_t first, std::size_t count, void* out) {
                       auto* o = static_cast<double*>(out);
                       for (std::size_t i = 0; i < count; ++i) o[i] = value(first + i);
                     });
}

/// While one lives, HDF5 prints no error stack of its own: for calls whose
/// failure the caller handles (a fallback, or an exception that says it).
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// A scalar string attribute `name` on `where`.
void write_string_attribute(hid_t where, const std::string& name, const std::string& text);
/// The string attribute `name` of `where`.
std::string read_string_attribute(hid_t where, const std::string& name);

/// Rank 0's `text` on every rank of `comm` (collective; nothing with
/// MPI_COMM_NULL): what the ranks of a parallel write must agree on.
void broadcast_text(std::string& text, MPI_Comm comm);

}  // namespace reefsph::h5
