cloudfall_add_plugin(cf_diagnostics_ml91_stability SOURCES src/ml91_stability.cpp src/stability.cpp)
cloudfall_add_test(test_ml91_stability SOURCES tests/test_stability.cpp src/stability.cpp)
