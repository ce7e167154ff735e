/**
 * @file tqQualityArrays.h
 * @brief The VTK face's optional quality arrays (ComputeQuality): per-cell measures and a summary.
 *
 * Per cell: QuadQuality (Gmsh's eta about the quad's Newell normal, tqGeometry.h; NaN on
 * non-quads), and vtkMeshQuality's ScaledJacobian, AspectRatio, MinimumAngle and MaximumAngle
 * (quad measures on quads, triangle measures on triangles, NaN on other cells). Field data:
 * QuadQualityMinimum, QuadQualityMean, ScaledJacobianMinimum and AcceptableQuads (quads with a
 * scaled Jacobian of at least 0.3 and every angle within 45..135 degrees, Verdict's acceptable
 * ranges).
 */
#ifndef tqQualityArrays_h
#define tqQualityArrays_h

#include "TriToQuadFiltersModule.h" // for the export macro

class vtkPolyData;

namespace tritoquad
{

/// maximumLanes: at most that many quads measured at once (0: as many as the processor can, see
/// ScoringLanes); the values are the same whatever the width, the tests check each.
TRITOQUADFILTERS_EXPORT void AddQualityArrays(vtkPolyData* output, int maximumLanes = 0);

/// The five measures of one quad from its corners (QuadQuality, ScaledJacobian, AspectRatio,
/// MinimumAngle, MaximumAngle), as AddQualityArrays computes them; it measures most quads several
/// at a time to the same values.
TRITOQUADFILTERS_EXPORT void QuadMeasures(const double p[4][3], double v[5]);

} // namespace tritoquad

#endif
