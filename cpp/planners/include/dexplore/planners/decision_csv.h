#pragma once
/// @file decision_csv.h
/// decisions.csv, one line per planner decision. `dexplore run` writes it from
/// the episode (python/dexplore/episode.py) and each dexplored from its own
/// planner (DaemonConfig::decisions_csv); the lockstep test holds the two
/// byte-identical, so both follow this header and these number formats.

#include <string>

#include "dexplore/planners/planner.h"

namespace dexplore {

/// The header line, without the newline.
const char* DecisionCsvHeader();

/// One decision of robot `robot` as a line, without the newline: every number
/// with three decimals (printf "%.3f"), ppi_changed as 0 or 1.
std::string DecisionCsvRow(int robot, const DecisionRecord& record);

}  // namespace dexplore
