// Inputs of the hard cases (hard_cases.cpp): NaN and Inf where the spec leaves a result
// undefined; for LINEAR filtering, texel centres, face edges and corners approached, the exact
// corners and edges; for the other parameterizations, their poles, seams, rims and folds
// approached.
#pragma once

#include "case_builder.hpp"

namespace envmap {

CaseInputs undefinedDirections();
CaseInputs undefinedVectors(bool refracts);
CaseInputs texelCentres(int size);
CaseInputs faceEdgeApproach(int size);
CaseInputs faceCornerApproach(int size);
CaseInputs exactCornersAndEdges();
CaseInputs aroundPole(int axis, double sign);
CaseInputs seamSweep();
CaseInputs rimSweep();
CaseInputs foldSweep();

}  // namespace envmap
