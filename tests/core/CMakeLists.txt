add_grft_test(test_core SOURCES table_test.cpp files_test.cpp toml_test.cpp quadrature_test.cpp schema_test.cpp
              DEPENDS grft::core nlohmann_json::nlohmann_json)
