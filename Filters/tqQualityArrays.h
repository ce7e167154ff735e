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

class vtkPolyData;

namespace tritoquad
{

void AddQualityArrays(vtkPolyData* output);

} // namespace tritoquad

#endif
