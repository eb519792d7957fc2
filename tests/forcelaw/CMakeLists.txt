add_grft_test(test_forcelaw SOURCES laws_test.cpp parameter_set_test.cpp schema_test.cpp plausibility_test.cpp DEPENDS grft::forcelaw)
