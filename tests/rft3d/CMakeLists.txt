add_grft_test(test_rft3d
  SOURCES body_test.cpp mesh_io_test.cpp law_test.cpp rft3d_test.cpp motion_test.cpp
          alpha_fit_test.cpp
  DEPENDS grft::rft3d Boost::boost)
