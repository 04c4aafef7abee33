# The PPI field of peer intent.
dexplore_add_library(intent
  SOURCES ppi_field.cc
  DEPS dexplore::map dexplore::common)
