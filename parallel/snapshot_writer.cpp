/// \file snapshot_writer.cpp
#include "parallel/snapshot_writer.hpp"

#include <hdf5.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace reefsph {

namespace {
static_assert(sizeof(hid_t) == sizeof(H5Handle::Id), "H5Handle holds a hid_t");

void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
}
/// `id` held by a handle that closes it with `closer`; a negative id (the
/// call failed) throws, naming `what`.
H5Handle hold(hid_t id, herr_t (*closer)(hid_t), const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return H5Handle(id, closer);
}
}  // namespace

/// Rows [offset, offset + n) of a dataset of `total` rows and `cols` columns
/// (1: a vector). In a parallel run every rank calls it (collective create
/// and write), a rank without particles with an empty selection.
void SnapshotWriter::write_dataset(std::int64_t where, const char* name, std::int64_t type, const void* data,
                                   std::size_t n, std::size_t cols) const {
  const int rank = cols == 1 ? 1 : 2;
  hsize_t dims[2] = {total_, cols};
  const H5Handle file_space = hold(H5Screate_simple(rank, dims, nullptr), H5Sclose, "H5Screate_simple");
  const H5Handle ds = hold(H5Dcreate2(where, name, type, file_space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                           H5Dclose, std::string("creating dataset ") + name);
  hsize_t start[2] = {offset_, 0}, count[2] = {n, cols};
  const H5Handle mem_space = hold(H5Screate_simple(rank, count, nullptr), H5Sclose, "H5Screate_simple");
  if (n > 0) {
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "H5Sselect_hyperslab");
  } else {
    H5Sselect_none(file_space.get());
    H5Sselect_none(mem_space.get());
  }
  if (total_ > 0) check(H5Dwrite(ds.get(), type, mem_space.get(), file_space.get(), transfer_.get(), data), "H5Dwrite");
}

SnapshotWriter::SnapshotWriter(const std::filesystem::path& dir, MPI_Comm comm)
    : dir_(dir), access_(H5P_DEFAULT, nullptr), transfer_(H5P_DEFAULT, nullptr), comm_(comm) {
  if (comm_ != MPI_COMM_NULL) {
    MPI_Comm_rank(comm_, &rank_);
    access_ = hold(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate");
    check(H5Pset_fapl_mpio(access_.get(), comm_, MPI_INFO_NULL), "H5Pset_fapl_mpio");
    transfer_ = hold(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "H5Pcreate");
    check(H5Pset_dxpl_mpio(transfer_.get(), H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  }
  const auto path = (dir_ / "snapshots.h5").string();
  H5Handle file =
      hold(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access_.get()), H5Fclose, "creating " + path);
  hold(H5Gcreate2(file.get(), "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating /snapshots");
  check(file.close(), "H5Fclose");
}

SnapshotWriter::~SnapshotWriter() = default;

// The file is open only while a snapshot is written: between snapshots it is
// closed and complete, so it can be read during a run and survives a crash.

void SnapshotWriter::write(const SimState& st) {
  const auto& ps = st.particles;
  const std::size_t n = ps.owned();
  // This rank's rows follow the lower ranks' (rank order, then cell order).
  total_ = n;
  offset_ = 0;
  if (comm_ != MPI_COMM_NULL) {
    unsigned long local = n, before = 0, all = 0;
    MPI_Exscan(&local, &before, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm_);
    MPI_Allreduce(&local, &all, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm_);
    offset_ = rank_ == 0 ? 0 : before;
    total_ = all;
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", entries_.size());
  const std::string group = std::string("/snapshots/") + name;
  const auto path = (dir_ / "snapshots.h5").string();
  H5Handle file = hold(H5Fopen(path.c_str(), H5F_ACC_RDWR, access_.get()), H5Fclose, "reopening " + path);
  H5Handle g =
      hold(H5Gcreate2(file.get(), group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating " + group);
  {
    const H5Handle sp = hold(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
    const H5Handle a =
        hold(H5Acreate2(g.get(), "time", H5T_NATIVE_DOUBLE, sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "time");
    check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &st.time), "H5Awrite time");
    const H5Handle b =
        hold(H5Acreate2(g.get(), "step", H5T_NATIVE_LONG, sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "step");
    check(H5Awrite(b.get(), H5T_NATIVE_LONG, &st.step), "H5Awrite step");
  }
  ids_.assign(ps.id().begin(), ps.id().begin() + static_cast<long>(n));
  write_dataset(g.get(), "id", H5T_NATIVE_UINT64, ids_.data(), n, 1);
  buf_.resize(2 * n);
  for (int field = 0; field < 2; ++field) {
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 2; ++d) buf_[2 * i + d] = field == 0 ? ps.x(d)[i] : ps.v(d)[i];
    write_dataset(g.get(), field == 0 ? "position" : "velocity", H5T_NATIVE_DOUBLE, buf_.data(), n, 2);
  }
  // Vertex connectivity 0..N-1, shared by every snapshot of N particles:
  // ParaView draws points only as cells, and XDMF's Polyvertex topology
  // needs it explicitly.
  const std::string vertices = "vertices_" + std::to_string(total_);
  if (H5Lexists(file.get(), vertices.c_str(), H5P_DEFAULT) <= 0) {
    ids_.resize(n);
    for (std::size_t i = 0; i < n; ++i) ids_[i] = offset_ + i;
    write_dataset(file.get(), vertices.c_str(), H5T_NATIVE_UINT64, ids_.data(), n, 1);
  }
  write_dataset(g.get(), "density", H5T_NATIVE_DOUBLE, ps.rho().data(), n, 1);
  write_dataset(g.get(), "pressure", H5T_NATIVE_DOUBLE, ps.p().data(), n, 1);
  check(g.close(), "H5Gclose");
  check(file.close(), "H5Fclose");
  entries_.push_back({group, st.time, static_cast<std::size_t>(total_)});
  if (rank_ == 0) write_xdmf();
}

void SnapshotWriter::write_xdmf() const {
  const auto tmp = dir_ / "snapshots.xdmf.tmp";
  {
    std::ofstream o(tmp);
    o.precision(17);
    o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& e : entries_) {
      const std::string n = std::to_string(e.n);
      auto item = [&](const std::string& ds, const std::string& dims, const char* type, int prec) {
        o << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"" << prec
          << "\" Format=\"HDF\">snapshots.h5:" << e.group << "/" << ds << "</DataItem>\n";
      };
      o << "   <Grid Name=\"" << e.group.substr(e.group.rfind('/') + 1) << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << e.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
        << "     <DataItem Dimensions=\"" << n
        << "\" NumberType=\"UInt\" Precision=\"8\" Format=\"HDF\">snapshots.h5:/vertices_" << n << "</DataItem>\n"
        << "    </Topology>\n"
        << "    <Geometry GeometryType=\"XY\">\n";
      item("position", n + " 2", "Float", 8);
      o << "    </Geometry>\n    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
      item("velocity", n + " 2", "Float", 8);
      o << "    </Attribute>\n    <Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Node\">\n";
      item("density", n, "Float", 8);
      o << "    </Attribute>\n    <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">\n";
      item("pressure", n, "Float", 8);
      o << "    </Attribute>\n    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n";
      item("id", n, "UInt", 8);
      o << "    </Attribute>\n   </Grid>\n";
    }
    o << "  </Grid>\n </Domain>\n</Xdmf>\n";
    if (!o) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, dir_ / "snapshots.xdmf");
}

}  // namespace reefsph
