# Plan exchange: the LCM plan codec, plan stores, relay policies, the
# CommsLayer interface and its in-process implementation.
dexplore_add_library(gossip
  SOURCES comms_factory.cc plan_codec.cc plan_gossip.cc plan_store.cc relay_policy.cc
  DEPS dexplore::map dexplore::common dexplore::msgs)
