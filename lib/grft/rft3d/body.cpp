// Placeholder: implemented by the body/mesh work (see body.hpp).
#include "grft/rft3d/body.hpp"
