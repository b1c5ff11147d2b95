/// \file h5_handle.hpp
/// An HDF5 identifier that closes itself: every file, group, dataset,
/// dataspace, attribute and property list the snapshot writer opens is held
/// by one, so that every path out of a write (an exception included) closes
/// what it opened.
#pragma once

#include <cstdint>
#include <utility>

namespace reefsph {

class H5Handle {
 public:
  using Id = std::int64_t;               // hid_t
  using Closer = int (*)(std::int64_t);  // H5Fclose, H5Dclose, ... (herr_t f(hid_t))

  H5Handle() = default;
  H5Handle(Id id, Closer closer) : id_(id), close_(closer) {}
  ~H5Handle() { close(); }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  H5Handle& operator=(H5Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }

  Id get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Close now; returns the closer's status (negative on failure), 0 when
  /// there was nothing to close.
  int close() {
    if (id_ < 0 || !close_) return 0;
    const int status = close_(id_);
    id_ = -1;
    return status;
  }

 private:
  Id id_ = -1;
  Closer close_ = nullptr;
};

}  // namespace reefsph
