// SPDX-License-Identifier: MIT
// bdd/bdd.hpp -- the whole embeddable library.
#ifndef BDD_BDD_HPP
#define BDD_BDD_HPP

#include "bdd/calibration.hpp"
#include "bdd/config.hpp"
#include "bdd/detector.hpp"
#include "bdd/deviation_detector.hpp"
#include "bdd/deviation_epoch_detector.hpp"
#include "bdd/epoch_detector.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/sample_distribution.hpp"
#include "bdd/snapshot.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

#endif  // BDD_BDD_HPP
