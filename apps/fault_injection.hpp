/// \file fault_injection.hpp
/// Faults made on purpose, for the tests of the failure paths: the
/// environment variable REEFSPH_INJECT_FAULT, read once at the start of a run.
///
/// - `nan:STEP:ID`: after step STEP of the run proper, particle ID's density
///   becomes NaN (on the rank that owns it): the health check must stop the
///   run (exit 3) before the NaN reaches a result file.
/// - `error:STEP:RANK`: after step STEP, rank RANK fails with an error: every
///   rank must come down with its message (exit 1), never hang.
///
/// Unset or empty: nothing. Any other value is bad input (exit 2).
#pragma once

#include <cstdint>

#include "core/run/simulation.hpp"

namespace reefsph {

struct InjectedFault {
  enum class Kind { none, nan, error } kind = Kind::none;
  long step = 0;
  std::uint64_t target = 0;  // particle id (nan) or rank (error)

  /// From REEFSPH_INJECT_FAULT; InputError naming it when malformed.
  static InjectedFault from_environment();
  /// Make the fault if the run proper just finished its step.
  void apply(Simulation& sim, int rank) const;
};

}  // namespace reefsph
