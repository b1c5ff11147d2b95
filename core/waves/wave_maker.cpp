/// \file wave_maker.cpp
#include "core/waves/wave_maker.hpp"

#include <cmath>

namespace reefsph {

WaveMaker::WaveMaker(const WaveParams& wave, double g, double dp, double paddle_x0)
    : wave_(wave),
      target_{wave.height, wave.period, wave.ramp_periods},
      K_(reefsph::wave_number(target_.omega(), wave.depth, g)),
      A_(piston_transfer(K_, wave.depth)),
      x0_(paddle_x0),
      eta0_offset_(wave.eta0_offset_over_dp * dp) {}

void WaveMaker::drive(PaddleState& pd, double eta0, double t) const {
  pd.eta_0 = std::isfinite(eta0) ? eta0 : 0.0;
  pd.eta_d = target_.eta(t);
  const double drive = wave_.absorbing ? 2.0 * pd.eta_d - pd.eta_0 : pd.eta_d;
  pd.v = target_.omega() / A_ * drive;
  // A weak restoring term -x/(n T) bounds the drift the law picks up from
  // any offset of the settled still-water level.
  if (wave_.drift_periods > 0.0) pd.v -= pd.x / (wave_.drift_periods * wave_.period);
}

}  // namespace reefsph
