#include "tqCandidatePairs.h"

#include "tqGeometry.h" // QuadQuality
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
        // The quad's corners: B, C, A of triangle t (its half-edge h runs from A to B) and W of
        // u.
        vtkIdType ids[4];
        QuadCorners(tris, topology, h, ids);
        const double* c[4] = { point(ids[0]), point(ids[1]), point(ids[2]), point(ids[3]) };
        // Crease protection: the normals differ by at most the feature angle. Unnormalised
        // (cross products of A's and B's sides) and compared through their lengths: every
        // manifold edge of the mesh comes through here.
        double ab[3], ac[3], ba[3], bw[3], nt[3], nu[3];
        for (int k = 0; k < 3; ++k)
        {
          ab[k] = c[0][k] - c[2][k];
          ac[k] = c[1][k] - c[2][k];
          ba[k] = -ab[k];
          bw[k] = c[3][k] - c[0][k];
        }
        vtkMath::Cross(ab, ac, nt);
        vtkMath::Cross(ba, bw, nu);
        const double lt = vtkMath::Norm(nt);
        const double lu = vtkMath::Norm(nu);
        if (!(lt > 0.0 && lu > 0.0) || vtkMath::Dot(nt, nu) < cosFeature * lt * lu)
        {
          continue;
        }
        // Shape: strictly convex about the mean of the unit normals (here scaled by lt lu), and
        // good enough.
        const double mean[3] = { nt[0] * lu + nu[0] * lt, nt[1] * lu + nu[1] * lt,
          nt[2] * lu + nu[2] * lt };
        const double eta = QuadQuality(c[0], c[1], c[2], c[3], mean);
        if (eta < 0.0 || eta < options.MinimumQuality)
        {
          continue;
        }
        quality[h] = quality[twin] = static_cast<float>(eta);
      }
    });
}

} // namespace tritoquad
