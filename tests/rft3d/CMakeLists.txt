add_grft_test(test_rft3d
  SOURCES body_test.cpp mesh_io_test.cpp
  DEPENDS grft::rft3d)
