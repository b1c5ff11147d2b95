/// \file snapshot_writer.cpp
#include "parallel/snapshot_writer.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "parallel/h5_util.hpp"

namespace reefsph {

using h5::check;
using h5::hold;

SnapshotWriter::SnapshotWriter(const std::filesystem::path& dir, MPI_Comm comm, std::optional<std::size_t> resume_from,
                               std::string stem)
    : dir_(dir), stem_(std::move(stem)), access_(H5P_DEFAULT, nullptr), transfer_(H5P_DEFAULT, nullptr), comm_(comm) {
  h5::Access a = h5::access_for(comm_);
  access_ = std::move(a.file);
  transfer_ = std::move(a.transfer);
  rank_ = a.rank;
  if (resume_from) {
    reopen(*resume_from);
    return;
  }
  const auto path = (dir_ / (stem_ + ".h5")).string();
  H5Handle file =
      hold(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access_.get()), H5Fclose, "creating " + path);
  hold(H5Gcreate2(file.get(), "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating /snapshots");
  check(file.close(), "H5Fclose");
}

SnapshotWriter::~SnapshotWriter() = default;

namespace {

/// The snapshot groups of an open snapshots.h5, in write order (they are
/// named by their index).
std::vector<std::string> snapshot_names(hid_t file, const std::string& path) {
  H5Handle g = hold(H5Gopen2(file, "/snapshots", H5P_DEFAULT), H5Gclose, path + ": opening /snapshots");
  H5G_info_t info;
  check(H5Gget_info(g.get(), &info), "H5Gget_info");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[64];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0)
      throw std::runtime_error("HDF5: " + path + ": reading the snapshot names failed");
    names.emplace_back(name);
  }
  return names;
}

void require_snapshots(const std::vector<std::string>& names, std::size_t keep, const std::string& path) {
  if (names.size() < keep)
    throw std::runtime_error(path + " holds " + std::to_string(names.size()) + " snapshots, fewer than the " +
                             std::to_string(keep) + " the checkpoint counted: it is not this run's file");
}

/// Unlink the snapshots from index `keep` on, in place.
void trim_in_place(const std::string& path, std::size_t keep) {
  H5Handle file = hold(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "reopening " + path);
  const auto names = snapshot_names(file.get(), path);
  require_snapshots(names, keep, path);
  for (std::size_t i = keep; i < names.size(); ++i) {
    const std::string group = "/snapshots/" + names[i];
    check(H5Ldelete(file.get(), group.c_str(), H5P_DEFAULT), "removing " + group);
  }
  check(file.close(), "closing " + path);
}

/// A new file holding the first `keep` snapshots and the vertex lists,
/// copied from the old one, put in its place.
void rebuild(const std::filesystem::path& path, std::size_t keep) {
  const std::string p = path.string(), tmp = p + ".tmp";
  {
    H5Handle old = hold(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "reading " + p);
    const auto names = snapshot_names(old.get(), p);
    require_snapshots(names, keep, p);
    H5Handle out = hold(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "creating " + tmp);
    hold(H5Gcreate2(out.get(), "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "creating /snapshots");
    for (std::size_t i = 0; i < keep; ++i) {
      const std::string g = "/snapshots/" + names[i];
      check(H5Ocopy(old.get(), g.c_str(), out.get(), g.c_str(), H5P_DEFAULT, H5P_DEFAULT), "copying " + g);
    }
    H5G_info_t info;
    check(H5Gget_info(old.get(), &info), "H5Gget_info");
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char name[64];
      if (H5Lget_name_by_idx(old.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0)
        continue;
      if (std::string(name).rfind("vertices_", 0) == 0)
        check(H5Ocopy(old.get(), name, out.get(), name, H5P_DEFAULT, H5P_DEFAULT), std::string("copying ") + name);
    }
    check(out.close(), "closing " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void SnapshotWriter::reopen(std::size_t keep) {
  const auto path = dir_ / (stem_ + ".h5");
  const std::string p = path.string();
  // Rank 0 alone puts the file right; the others wait for its word.
  std::string failure;
  if (rank_ == 0) {
    try {
      const h5::QuietErrors quiet;
      trim_in_place(p, keep);
    } catch (const std::exception&) {
      // A write that failed part-way (a full disk) can leave the file
      // damaged past its last complete snapshot: copy the complete ones.
      try {
        rebuild(path, keep);
      } catch (const std::exception& e) {
        failure = std::string(e.what()) + " (" + p + " cannot be continued: move it away to resume without it)";
      }
    }
    if (failure.empty()) try {
        H5Handle file = hold(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "reading " + p);
        const auto names = snapshot_names(file.get(), p);
        for (std::size_t i = 0; i < keep; ++i) {
          const std::string group = "/snapshots/" + names[i];
          const H5Handle gi = hold(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT), H5Gclose, "opening " + group);
          double t = 0.0;
          const H5Handle a = hold(H5Aopen(gi.get(), "time", H5P_DEFAULT), H5Aclose, group + ": time");
          check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &t), group + ": reading time");
          const H5Handle ds = hold(H5Dopen2(gi.get(), "id", H5P_DEFAULT), H5Dclose, group + "/id");
          const H5Handle sp = hold(H5Dget_space(ds.get()), H5Sclose, "H5Dget_space");
          entries_.push_back({group, t, static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp.get()))});
        }
      } catch (const std::exception& e) {
        failure = e.what();
      }
  }
  h5::broadcast_text(failure, comm_);
  if (!failure.empty()) throw std::runtime_error(failure);
  // Off rank 0 only the count matters (it names the next group).
  if (rank_ != 0) entries_.assign(keep, Entry{"", 0.0, 0});
  if (rank_ == 0) write_xdmf();
}

// The file is open only while a snapshot is written: between snapshots it is
// closed and complete, so it can be read during a run and survives a crash.

void SnapshotWriter::write(const SimState& st) {
  const auto& ps = st.particles;
  const std::size_t n = ps.owned();
  // This rank's rows follow the lower ranks' (rank order, then cell order).
  const h5::Rows rows = h5::rows_of(n, comm_);
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", entries_.size());
  const std::string group = std::string("/snapshots/") + name;
  const auto path = (dir_ / (stem_ + ".h5")).string();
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
  const hid_t xfer = transfer_.get();
  h5::write_ids(g.get(), ps.id().data(), n, rows, xfer);
  // Positions and velocities are rows of two, interleaved from two columns
  // a chunk at a time: no copy of the particles' size is ever made.
  for (const int first_col : {ParticleSet<2>::kX, ParticleSet<2>::kV}) {
    const double* cx = ps.data(first_col);
    const double* cy = ps.data(first_col + 1);
    h5::write_rows_chunked(g.get(), first_col == ParticleSet<2>::kX ? "position" : "velocity", H5T_NATIVE_DOUBLE, n, 2,
                           rows, xfer, [&](std::size_t from, std::size_t count, void* out) {
                             auto* o = static_cast<double*>(out);
                             for (std::size_t i = 0; i < count; ++i) {
                               o[2 * i] = cx[from + i];
                               o[2 * i + 1] = cy[from + i];
                             }
                           });
  }
  // Vertex connectivity 0..N-1, shared by every snapshot of N particles:
  // ParaView draws points only as cells, and XDMF's Polyvertex topology
  // needs it explicitly.
  const std::string vertices = "vertices_" + std::to_string(rows.total);
  if (H5Lexists(file.get(), vertices.c_str(), H5P_DEFAULT) <= 0)
    h5::write_rows_chunked(file.get(), vertices, H5T_NATIVE_UINT64, n, 1, rows, xfer,
                           [&](std::size_t from, std::size_t count, void* out) {
                             auto* o = static_cast<std::uint64_t*>(out);
                             for (std::size_t i = 0; i < count; ++i) o[i] = rows.offset + from + i;
                           });
  h5::write_rows(g.get(), "density", H5T_NATIVE_DOUBLE, ps.rho().data(), n, 1, rows, xfer);
  // From the pressure column, or eq. (10) of the density where the set holds none.
  h5::write_values(g.get(), "pressure", n, rows, xfer, [&](std::size_t i) { return ps.pressure(i); });
  check(g.close(), "H5Gclose");
  check(file.close(), "H5Fclose");
  entries_.push_back({group, st.time, static_cast<std::size_t>(rows.total)});
  if (rank_ == 0) write_xdmf();
}

void SnapshotWriter::write_xdmf() const {
  const auto tmp = dir_ / (stem_ + ".xdmf.tmp");
  {
    std::ofstream o(tmp);
    o.precision(17);
    o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& e : entries_) {
      const std::string n = std::to_string(e.n);
      auto item = [&](const std::string& ds, const std::string& dims, const char* type, int prec) {
        o << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"" << prec
          << "\" Format=\"HDF\">" << stem_ << ".h5:" << e.group << "/" << ds << "</DataItem>\n";
      };
      o << "   <Grid Name=\"" << e.group.substr(e.group.rfind('/') + 1) << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << e.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
        << "     <DataItem Dimensions=\"" << n << "\" NumberType=\"UInt\" Precision=\"8\" Format=\"HDF\">" << stem_
        << ".h5:/vertices_" << n << "</DataItem>\n"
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
    if (!o.flush()) {
      o.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string() + " (disk full?)");
    }
  }
  std::filesystem::rename(tmp, dir_ / (stem_ + ".xdmf"));
}

}  // namespace reefsph
