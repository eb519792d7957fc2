# Three-dimensional granular RFT (Li, Zhang & Goldman 2013) for any rigid
# body and motion: bodies as closed triangle surfaces (primitives, STL/OBJ
# meshes read with Assimp), the element laws, rigid motion, trajectories and
# quasi-static equilibria, and the Ceres fit of Li's Fourier form to DEM maps.
grft_module(rft3d DEPENDS grft::core grft::lift Eigen3::Eigen Ceres::ceres
            PRIVATE_DEPENDS assimp::assimp)
