/// \file stop_signals.hpp
/// SIGINT and SIGTERM during a run: the first asks the run to stop at the
/// end of the step under way, with a checkpoint to resume from; a second
/// ends the process at once (the signal's default action).
#pragma once

namespace reefsph {

/// Install the handlers (once per process; later calls do nothing), and
/// ignore SIGXFSZ, so that a file-size limit is a write error.
void install_stop_signals();
/// The signal that asked for a stop, 0 while none has.
int stop_signal();

}  // namespace reefsph
