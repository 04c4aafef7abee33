# What robots exchange: the LCM channel names, message authentication (HMAC-SHA256, OpenSSL), the LCM plan codec, plan stores, relay policies, a
# robot's gossip endpoint, the validating decoders of poses, scans and map
# tiles (messages), and PlanGossip (N endpoints on a fixed graph).
dexplore_add_library(gossip
  SOURCES auth.cc channels.cc gossip_endpoint.cc messages.cc plan_codec.cc plan_gossip.cc plan_store.cc relay_policy.cc
  DEPS dexplore::map dexplore::common dexplore::sensing dexplore::msgs)
target_link_libraries(dexplore_gossip PRIVATE OpenSSL::Crypto)
