/**
 * @file tqCandidatePairs.h
 * @brief Step 2 of the method (before stage 1): which neighbouring triangles may be joined into a
 * quad, and how good that quad would be.
 *
 * Admissible pair: two usable triangles sharing a manifold edge traversed in opposite directions
 * (consistent orientation), whose normals differ by at most the feature angle (creases are never
 * crossed), whose union is a strictly convex quad (every corner turns the same way about the
 * pair's mean normal and lies between 1 and 179 degrees, see tqGeometry.h), whose quality eta is
 * at least the minimum quality, and whose region labels (when given) are equal.
 */
#ifndef tqCandidatePairs_h
#define tqCandidatePairs_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology

#include <vector> // for the per-half-edge qualities

namespace tritoquad
{

struct PairingOptions
{
  /// Largest angle between the two triangles' normals, in degrees (0..180).
  double FeatureAngle = 30.0;
  /// Smallest admissible quad quality eta (0..1).
  double MinimumQuality = 0.0;
  /// Optional per-triangle labels (region, material): pairs only join equal labels.
  const double* RegionLabels = nullptr;
  /// Optional per-triangle flags: only triangles with a non-zero flag are paired.
  const unsigned char* Usable = nullptr;
  /// At most this many candidates scored at once (1, 2, 4 or 8; 0: as many as the processor
  /// can, see ScoringLanes). The scores are the same whatever the width; the tests check each.
  int MaximumLanes = 0;
};

/**
 * How many candidates ScoreCandidatePairs scores at once when asked for at most maximum (0: no
 * limit): 8 where the processor has AVX-512, 4 where it has AVX2 (both chosen at run time, GCC
 * builds on x86-64), 2 with SSE2 (x86-64's baseline), else 1.
 */
TRITOQUADFILTERS_EXPORT int ScoringLanes(int maximum = 0);

/**
 * The score of one candidate pair from its quad's corners (B, C, A, W: QuadCorners): its eta
 * (QuadQuality about the mean of the two triangles' normals) when the normals differ by at most
 * the feature angle (cosFeature: its cosine) and the quad is strictly convex, else -1.
 * ScoreCandidatePairs computes the same, several candidates at a time (ScoringLanes).
 */
TRITOQUADFILTERS_EXPORT double CandidateScore(const double* const corners[4], double cosFeature);

/**
 * Score every candidate pair: quality[h] is the pair's eta when joining the triangles across
 * half-edge h is admissible, else -1 (both half-edges of an edge carry the same value).
 * points: 3 doubles per point; tris: 3 point ids per triangle. Runs in parallel with vtkSMPTools;
 * the result does not depend on the thread count.
 */
TRITOQUADFILTERS_EXPORT void ScoreCandidatePairs(const double* points, const vtkIdType* tris,
  const MeshTopology& topology, const PairingOptions& options, LargeVector<float>& quality);

} // namespace tritoquad

#endif
