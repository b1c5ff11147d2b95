// The chunked row writer of the result files (h5::write_rows_chunked): the
// dataset it writes holds every rank's rows in rank order, whatever the chunk
// size, however many rows each rank holds (none, fewer than a chunk, a
// chunk and a part), exactly as the one-array writer (h5::write_rows) writes
// them. Run as one process and under mpirun at three ranks, where the ranks
// hold different numbers of chunks and so make writes with empty
// selections while others still write.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "h5_support.hpp"
#include "parallel/h5_util.hpp"

namespace {

using reefsph::h5::Access;
using reefsph::h5::access_for;
using reefsph::h5::hold;
using reefsph::h5::Rows;
using reefsph::h5::rows_of;

int rank_in(MPI_Comm comm) {
  int r = 0;
  if (comm != MPI_COMM_NULL) MPI_Comm_rank(comm, &r);
  return r;
}
int size_of(MPI_Comm comm) {
  int s = 1;
  if (comm != MPI_COMM_NULL) MPI_Comm_size(comm, &s);
  return s;
}

/// The value of column c of global row g: distinct for every row and column.
double value(std::uint64_t g, int c) { return 1.5 * static_cast<double>(g) - 1000.0 * c; }

/// One file (a path shared by the ranks) with dataset "chunked" (2 columns,
/// through the chunked writer, chunks of `chunk` rows), "whole" (the same
/// rows from one array, write_rows) and "index" (one column of uint64: the
/// global row number); this rank holds `n` rows.
std::string write_file(MPI_Comm comm, std::size_t n, std::size_t chunk, const std::string& tag) {
  std::string shared =
      (std::filesystem::temp_directory_path() /
       ("reefsph_h5_rows_" + tag + "_" + std::to_string(size_of(comm)) + "_" + std::to_string(getpid()) + ".h5"))
          .string();
  if (comm != MPI_COMM_NULL) {  // rank 0's name (its pid) on every rank
    int len = static_cast<int>(shared.size());
    MPI_Bcast(&len, 1, MPI_INT, 0, comm);
    shared.resize(static_cast<std::size_t>(len));
    MPI_Bcast(shared.data(), len, MPI_CHAR, 0, comm);
  }
  const Access a = access_for(comm);
  const Rows rows = rows_of(n, comm);
  std::vector<double> whole(2 * n + 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) whole[2 * i + static_cast<std::size_t>(c)] = value(rows.offset + i, c);
  const auto file = hold(H5Fcreate(shared.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, a.file.get()), H5Fclose, "create");
  reefsph::h5::write_rows(file.get(), "whole", H5T_NATIVE_DOUBLE, whole.data(), n, 2, rows, a.transfer.get());
  reefsph::h5::write_rows_chunked(
      file.get(), "chunked", H5T_NATIVE_DOUBLE, n, 2, rows, a.transfer.get(),
      [&](std::size_t first, std::size_t count, void* out) {
        auto* o = static_cast<double*>(out);
        for (std::size_t i = 0; i < count; ++i)
          for (int c = 0; c < 2; ++c) o[2 * i + static_cast<std::size_t>(c)] = value(rows.offset + first + i, c);
      },
      chunk);
  reefsph::h5::write_rows_chunked(
      file.get(), "index", H5T_NATIVE_UINT64, n, 1, rows, a.transfer.get(),
      [&](std::size_t first, std::size_t count, void* out) {
        auto* o = static_cast<std::uint64_t*>(out);
        for (std::size_t i = 0; i < count; ++i) o[i] = rows.offset + first + i;
      },
      chunk);
  return shared;
}

/// On rank 0, after every rank has closed the file: the datasets hold
/// `total` rows, each the value of its global row.
void expect_rows(MPI_Comm comm, const std::string& path, std::size_t total) {
  if (comm != MPI_COMM_NULL) MPI_Barrier(comm);
  if (rank_in(comm) != 0) return;
  const auto file = hold(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  const auto chunked = reefsph::testing::read<double>(file.get(), "chunked", H5T_NATIVE_DOUBLE);
  const auto whole = reefsph::testing::read<double>(file.get(), "whole", H5T_NATIVE_DOUBLE);
  const auto index = reefsph::testing::read<std::uint64_t>(file.get(), "index", H5T_NATIVE_UINT64);
  ASSERT_EQ(chunked.size(), 2 * total);
  ASSERT_EQ(index.size(), total);
  EXPECT_EQ(chunked, whole);
  for (std::size_t g = 0; g < total; ++g) {
    EXPECT_EQ(index[g], g);
    EXPECT_EQ(chunked[2 * g], value(g, 0)) << "row " << g;
    EXPECT_EQ(chunked[2 * g + 1], value(g, 1)) << "row " << g;
  }
  std::filesystem::remove(path);
}

/// Rows of rank r: kRows[r % 4] (at chunks of 4: a chunk and a part, none,
/// two and a part, fewer than one), times a scale.
constexpr std::array<std::size_t, 4> kRows{5, 0, 11, 1};
std::size_t rows_here(MPI_Comm comm, std::size_t scale) {
  return scale * kRows[static_cast<std::size_t>(rank_in(comm)) % 4];
}
std::size_t rows_all(MPI_Comm comm, std::size_t scale) {
  std::size_t t = 0;
  for (int r = 0; r < size_of(comm); ++r) t += scale * kRows[static_cast<std::size_t>(r) % 4];
  return t;
}

TEST(H5Rows, ChunkedWriterWritesEveryRankRowsInOrder) {
  for (MPI_Comm comm : {MPI_COMM_WORLD, MPI_COMM_NULL}) {
    if (comm == MPI_COMM_NULL && size_of(MPI_COMM_WORLD) > 1) continue;  // one process only
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{4}, std::size_t{5}, std::size_t{64}}) {
      SCOPED_TRACE(testing::Message() << "chunk " << chunk << (comm == MPI_COMM_NULL ? ", no communicator" : ""));
      const std::size_t n = comm == MPI_COMM_NULL ? 13 : rows_here(comm, 1);
      const std::size_t total = comm == MPI_COMM_NULL ? 13 : rows_all(comm, 1);
      const auto path = write_file(comm, n, chunk, std::to_string(chunk));
      expect_rows(comm, path, total);
    }
  }
}

TEST(H5Rows, ChunkedWriterWritesManyChunks) {
  // The default chunk at 3,000 times the rows above: up to five chunks a rank.
  const std::size_t n = rows_here(MPI_COMM_WORLD, 3000), total = rows_all(MPI_COMM_WORLD, 3000);
  const auto path = write_file(MPI_COMM_WORLD, n, reefsph::h5::kChunkRows, "default");
  expect_rows(MPI_COMM_WORLD, path, total);
}

TEST(H5Rows, NoRowsAnywhereMakesAnEmptyDataset) {
  const auto path = write_file(MPI_COMM_WORLD, 0, 4, "empty");
  expect_rows(MPI_COMM_WORLD, path, 0);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {  // one report, rank 0's; the others' failures still count
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
