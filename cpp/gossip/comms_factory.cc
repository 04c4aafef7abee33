#include "dexplore/gossip/comms_factory.h"

namespace dexplore {

std::unique_ptr<CommsLayer> MakeComms(const std::string& /*method*/, const MethodParams& /*params*/,
                                      int /*num_robots*/, uint64_t /*seed*/) {
  return nullptr;  // no method exchanges plans yet (DMCE family: gossip/)
}

}  // namespace dexplore
