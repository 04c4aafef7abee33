#include "dexplore/planners/decision_csv.h"

#include <cstdio>

namespace dexplore {

const char* DecisionCsvHeader() {
  return "robot,time_s,kind,reason,gain_m2,goal_x,goal_y,goal_distance_m,penalty_m2,best_gain_m2,"
         "best_penalty_m2,ppi_changed";
}

std::string DecisionCsvRow(int robot, const DecisionRecord& r) {
  char numbers[256];
  std::snprintf(numbers, sizeof numbers, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d", r.gain_m2, r.goal.x(),
                r.goal.y(), r.goal_distance_m, r.penalty_m2, r.best_gain_m2, r.best_penalty_m2,
                r.ppi_changed ? 1 : 0);
  char head[64];
  std::snprintf(head, sizeof head, "%d,%.3f,", robot, r.time_s);
  return std::string(head) + r.kind + "," + r.reason + "," + numbers;
}

}  // namespace dexplore
