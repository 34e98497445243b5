# Physics validations that run the whole host (labelled "validation").
cloudfall_add_test(test_validation_nbody SOURCES test_nbody.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_nbody PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_multigrid SOURCES test_multigrid_e2e.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_multigrid PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_cooling SOURCES test_cooling_e2e.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_cooling PRIVATE ${PROJECT_SOURCE_DIR}/core/include)

# The Evrard (1988) collapse to t = 3 (issue 3): ~2-3 minutes on two shared cores.
cloudfall_add_test(test_validation_evrard SOURCES test_evrard.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_evrard PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_paper SOURCES test_paper_direction.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_paper PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
