/// \file halo_plan.cpp
#include "parallel/halo_plan.hpp"

namespace reefsph {

void HaloPlan::clear() {
  export_[0].clear();
  export_[1].clear();
  import_pos_.clear();
  import_n_[0] = import_n_[1] = 0;
}

void HaloPlan::set_imports(std::size_t first, int n_lower, int n_upper) {
  import_n_[0] = n_lower;
  import_n_[1] = n_upper;
  import_pos_.resize(static_cast<std::size_t>(n_lower + n_upper));
  for (std::size_t k = 0; k < import_pos_.size(); ++k) import_pos_[k] = static_cast<std::uint32_t>(first + k);
}

void HaloPlan::reorder(std::span<const std::uint32_t> perm) {
  inverse_.resize(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i) inverse_[perm[i]] = static_cast<std::uint32_t>(i);
  for (auto& ex : export_)
    for (auto& e : ex) e = inverse_[e];
  for (auto& p : import_pos_) p = inverse_[p];
}

void HaloPlan::gather(const ParticleSet<2>& ps, std::span<const int> fields, int side, std::vector<double>& buf) const {
  const std::size_t nf = fields.size();
  const auto& ex = export_[side];
  buf.resize(ex.size() * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const int c = fields[f];
    if (ps.narrow(c)) {  // widened, exactly
      const float* col = ps.fcol(c).data();
      for (std::size_t k = 0; k < ex.size(); ++k) buf[k * nf + f] = static_cast<double>(col[ex[k]]);
    } else {
      const double* col = ps.data(c);
      for (std::size_t k = 0; k < ex.size(); ++k) buf[k * nf + f] = col[ex[k]];
    }
  }
}

void HaloPlan::scatter(ParticleSet<2>& ps, std::span<const int> fields, int side, std::span<const double> buf) const {
  const std::size_t nf = fields.size();
  for (int q = 0; q < import_n_[side]; ++q) {
    const std::size_t pos = slot(side, q);
    for (std::size_t f = 0; f < nf; ++f) ps.set_value(fields[f], pos, buf[static_cast<std::size_t>(q) * nf + f]);
  }
}

void HaloPlan::gather_packed(const ParticleSet<2>& ps, int side, std::vector<double>& buf) const {
  const auto w = static_cast<std::size_t>(ps.packed_width());
  const auto& ex = export_[side];
  buf.resize(ex.size() * w);
  for (std::size_t k = 0; k < ex.size(); ++k) ps.pack(ex[k], buf.data() + k * w);
}

void HaloPlan::scatter_packed(ParticleSet<2>& ps, int side, std::span<const double> buf) const {
  const auto w = static_cast<std::size_t>(ps.packed_width());
  for (int q = 0; q < import_n_[side]; ++q) ps.unpack(slot(side, q), buf.data() + static_cast<std::size_t>(q) * w);
}

}  // namespace reefsph
