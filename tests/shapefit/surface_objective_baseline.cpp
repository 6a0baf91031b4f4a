// The fit's objective once more, compiled for the x86-64 baseline only (no AVX2 clone) and under
// another name, so that tests/shapefit/test_surface_objective.cpp can check that the clone the
// library picks on this machine gives the same bits as the baseline any x86-64 machine runs.
#define ROCKCLUMP_NO_CLONES
#define surface_objective surface_objective_baseline
#include "../../shapefit/src/surface_objective.cpp"
