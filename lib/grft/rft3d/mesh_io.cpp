// Placeholder: implemented by the body/mesh work (see mesh_io.hpp).
#include "grft/rft3d/mesh_io.hpp"
