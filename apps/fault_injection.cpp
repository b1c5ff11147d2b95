/// \file fault_injection.cpp
#include "apps/fault_injection.hpp"

#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/scene/config.hpp"

namespace reefsph {

InjectedFault InjectedFault::from_environment() {
  InjectedFault f;
  const char* v = std::getenv("REEFSPH_INJECT_FAULT");
  if (!v || !*v) return f;
  const std::string text = v;
  std::istringstream in(text);
  std::string kind;
  char c1 = 0;
  long long target = -1;
  std::getline(in, kind, ':');
  in >> f.step >> c1 >> target;
  if (!in || c1 != ':' || f.step < 0 || target < 0 || !(in >> std::ws).eof() || (kind != "nan" && kind != "error"))
    throw InputError("REEFSPH_INJECT_FAULT = \"" + text + "\": expected nan:STEP:ID or error:STEP:RANK");
  f.kind = kind == "nan" ? Kind::nan : Kind::error;
  f.target = static_cast<std::uint64_t>(target);
  return f;
}

void InjectedFault::apply(Simulation& sim, int rank) const {
  if (kind == Kind::none || sim.state().step != step) return;
  if (kind == Kind::error) {
    if (static_cast<std::uint64_t>(rank) == target)
      throw std::runtime_error("injected fault (REEFSPH_INJECT_FAULT) after step " + std::to_string(step));
    return;
  }
  auto& ps = sim.state().particles;
  const auto id = ps.id();
  for (std::size_t i = 0; i < ps.owned(); ++i)
    if (id[i] == target) ps.rho()[i] = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace reefsph
