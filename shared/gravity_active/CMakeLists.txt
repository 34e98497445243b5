# cloudfall_gravity_active: what the gravity solvers (`direct`, `tree`, `multigrid`) share: for
# individual time steps the active set in the order of the SDK's MassiveParticles list, the write
# that leaves the inactive particles' a and phi as they were, and the per-particle gravity time step
# (2 eta eps_i / |g_i|)^(1/2); and the softening lengths of the other particle types (sinks).
# Static and position-independent with hidden visibility, like cloudfall_molecular: each plugin
# carries its own private copy.
add_library(cloudfall_gravity_active STATIC EXCLUDE_FROM_ALL src/gravity_active.cpp src/type_softening.cpp)
target_include_directories(cloudfall_gravity_active PUBLIC src)
target_link_libraries(cloudfall_gravity_active PUBLIC cloudfall_core)
set_target_properties(cloudfall_gravity_active PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
