# Physics validations that run the whole host (labelled "validation").
cloudfall_add_test(test_validation_nbody SOURCES test_nbody.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_nbody PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
