// Internal: the sub-model functions named in registry.cpp, one header per slot. Each is pure:
// geometry, coefficients (in the order its registry row declares them) and history in, force
// out. They are inline so that registry.cpp compiles every combination into one kernel.
#pragma once
#include "damping.h"
#include "normal.h"
#include "rolling.h"
#include "tangential.h"
