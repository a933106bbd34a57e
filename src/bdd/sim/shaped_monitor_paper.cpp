// SPDX-License-Identifier: MIT
// The paper detectors of every supported shape (see shaped_monitor.hpp).
#include "bdd/sim/shaped_monitor_table.hpp"

namespace bdd::sim::shaped_detail {
BDD_SIM_SHAPED_MONITOR_KIND(monitor_kind::paper)
}  // namespace bdd::sim::shaped_detail
