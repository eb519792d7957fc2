# The DEM (thesis Sec. 3.2): soft spheres with the Eq. 29 contact law, cell +
# Verlet neighbor lists, velocity-Verlet integration, beds and checkpoints.
if(GRFT_OPENMP)
  grft_module(dem DEPENDS grft::core grft::kinematics OpenMP::OpenMP_CXX)
  target_compile_definitions(grft_dem PUBLIC GRFT_HAVE_OPENMP=1)
else()
  grft_module(dem DEPENDS grft::core grft::kinematics)
  target_compile_options(grft_dem PRIVATE -Wno-unknown-pragmas)
endif()
# sqrt() without errno handling inlines to one instruction (IEEE-exact either
# way, so results do not change).
target_compile_options(grft_dem PRIVATE -fno-math-errno)
# FP operations never trap here (no FP exceptions are enabled), which lets the
# compiler if-convert and vectorise the branch-free Eq. 29 batch loop
# (system.cpp, PairBatch). Values are unchanged: it only permits evaluating
# both sides of a select.
target_compile_options(grft_dem PRIVATE -fno-trapping-math)
