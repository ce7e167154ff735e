#include "tqCandidatePairs.h"

#include "tqGeometry.h" // TriangleNormal, QuadQuality
#include "tqMemory.h"   // AssignLarge

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <cmath>

namespace tritoquad
{

//------------------------------------------------------------------------------
void ScoreCandidatePairs(const double* points, const vtkIdType* tris, const MeshTopology& topology,
  const PairingOptions& options, std::vector<float>& quality)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  AssignLarge(quality, numberOfHalfEdges, -1.0f);
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle));
  auto point = [points](vtkIdType id) { return points + 3 * id; };

  // Each manifold edge is scored once, from its lower half-edge, and written to both.
  vtkSMPTools::For(0, numberOfHalfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        const vtkIdType twin = topology.Twin[h];
        if (twin < h)
        {
          continue; // boundary, non-manifold, or scored from the twin
        }
        const vtkIdType t = TriangleOf(h);
        const vtkIdType u = TriangleOf(twin);
        if (options.Usable && (!options.Usable[t] || !options.Usable[u]))
        {
          continue;
        }
        if (options.RegionLabels && options.RegionLabels[t] != options.RegionLabels[u])
        {
          continue;
        }
        // Consistent orientation: the neighbour runs the common edge the other way.
        if (HalfEdgeStart(tris, h) != HalfEdgeEnd(tris, twin))
        {
          continue;
        }
        // Crease protection: the normals differ by at most the feature angle.
        double nt[3], nu[3];
        const vtkIdType* tp = tris + 3 * t;
        TriangleNormal(point(tp[0]), point(tp[1]), point(tp[2]), nt);
        const vtkIdType* up = tris + 3 * u;
        TriangleNormal(point(up[0]), point(up[1]), point(up[2]), nu);
        if (vtkMath::Dot(nt, nu) < cosFeature)
        {
          continue;
        }
        // Shape: strictly convex, and good enough.
        vtkIdType c[4];
        QuadCorners(tris, topology, h, c);
        const double mean[3] = { nt[0] + nu[0], nt[1] + nu[1], nt[2] + nu[2] };
        const double eta = QuadQuality(point(c[0]), point(c[1]), point(c[2]), point(c[3]), mean);
        if (eta < 0.0 || eta < options.MinimumQuality)
        {
          continue;
        }
        quality[h] = quality[twin] = static_cast<float>(eta);
      }
    });
}

} // namespace tritoquad
