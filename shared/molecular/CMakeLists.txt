# cloudfall_molecular: the thermodynamics of H / H2 / He gas of ML91 sec. 3 (y(T, rho) of eq. 3.4,
# u(T, rho) of eq. 3.1, mu of eq. 3.12, the E(H2) table and T(u, rho)) and the monotone Hermite
# interpolant, linked by the `molecular` EOS (its physics) and the `h2_co` cooling (its rate table
# and `cloudfall tabulate h2_co`, which has no EOS). Static and position-independent, with hidden
# visibility: each plugin carries its own private copy, so no library has to be found at run time.
add_library(cloudfall_molecular STATIC EXCLUDE_FROM_ALL
  src/molecular_eos_physics.cpp src/molecular_table.cpp)
target_include_directories(cloudfall_molecular PUBLIC src)
target_link_libraries(cloudfall_molecular PUBLIC cloudfall_core)  # units.hpp constants only
set_target_properties(cloudfall_molecular PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_molecular_gas
    SOURCES tests/test_molecular_eos_physics.cpp tests/test_adiabatic_index.cpp tests/test_molecular_table.cpp
    LIBRARIES cloudfall_molecular)
endif()
