#include "dexplore/planners/mmpf_wavefront.h"

#include <stdexcept>
#include <string>

namespace dexplore {

void WaveFront::Compute(const OccupancyGrid& belief, const std::vector<int>& sources, bool eight_connected,
                        std::vector<int32_t>* steps) {
  const int w = belief.width(), h = belief.height(), n = belief.size();
  steps->assign(static_cast<size_t>(n), kUnreached);
  queue_.resize(static_cast<size_t>(n));
  size_t head = 0, tail = 0;
  for (const int s : sources) {
    if (s < 0 || s >= n)
      throw std::invalid_argument("WaveFront: source cell " + std::to_string(s) + " is outside the grid of " +
                                  std::to_string(n) + " cells");
    if ((*steps)[static_cast<size_t>(s)] == 0) continue;
    (*steps)[static_cast<size_t>(s)] = 0;
    queue_[tail++] = s;
  }
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int neighbours = eight_connected ? 8 : 4;
  const uint8_t kFree = static_cast<uint8_t>(Cell::kFree);
  const std::vector<uint8_t>& cells = belief.cells();
  while (head < tail) {
    const int32_t c = queue_[head++];
    const int cx = c % w, cy = c / w;
    const int32_t next = (*steps)[static_cast<size_t>(c)] + 1;
    for (int k = 0; k < neighbours; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int32_t nb = ny * w + nx;
      if (cells[static_cast<size_t>(nb)] != kFree || (*steps)[static_cast<size_t>(nb)] != kUnreached) continue;
      (*steps)[static_cast<size_t>(nb)] = next;
      queue_[tail++] = nb;
    }
  }
}

}  // namespace dexplore
