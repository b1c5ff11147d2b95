// Reading snapshots.h5-style files in tests: whole datasets and the
// snapshot groups.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace reefsph::testing {

/// A whole dataset.
template <class T>
inline std::vector<T> read(hid_t file, const std::string& path, hid_t type) {
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("no dataset " + path);
  const hid_t sp = H5Dget_space(ds);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
  std::vector<T> v(n);
  if (n > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("cannot read " + path);
  H5Sclose(sp);
  H5Dclose(ds);
  return v;
}

/// The groups under /snapshots, in name (write) order.
inline std::vector<std::string> groups(hid_t file) {
  std::vector<std::string> names;
  const hid_t g = H5Gopen2(file, "/snapshots", H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[64];
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    names.emplace_back(name);
  }
  H5Gclose(g);
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace reefsph::testing
