#include "tqAllQuad.h"

#include "tqGeometry.h"       // TriangleNormal
#include "tqMemory.h"         // Prefetch
#include "tqPointPlacement.h" // DividedTriangleWeights, PlaceQuadInterior
#include "tqQuadFaces.h"      // QuadFaces
#include "tqQuadTemplates.h"  // QuadTemplate, NumberOfPieces
#include "tqTJoinPaths.h"     // MakeSplitSidesEven

#include "vtkMath.h" // Pi

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tritoquad
{
namespace
{
class AllQuadBuilder
{
public:
  AllQuadBuilder(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
    const MeshTopology& topology, const LargeVector<vtkIdType>& mate, const AllQuadOptions& options,
    AllQuadMesh& output, Monitor* monitor)
    : Points(points)
    , NumberOfPoints(numberOfPoints)
    , Tris(tris)
    , Topology(topology)
    , Faces(topology, mate)
    , Options(options)
    , Output(output)
    , Report(monitor)
    , CosFeature(std::cos(options.FeatureAngle * vtkMath::Pi() / 180.0))
  {
  }

  void Run()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    this->Output = AllQuadMesh();
    if (this->Options.Mode != AllQuadMode::KeepTriangles) // otherwise no edge gets a midpoint
    {
      AssignLarge<unsigned char>(this->Split, this->Topology.GetNumberOfEdges(), 0);
      AssignLarge<std::int32_t>(this->Midpoint, this->Topology.GetNumberOfEdges(), -1);
    }
    AssignLarge<unsigned char>(this->Divided, n, 0);
    AssignLarge<unsigned char>(this->Consumed, n, 0);

    this->MarkDividedTriangles();
    this->MarkForcedSplits();
    const SeamEdges& seams = this->Options.Seams;
    const bool distributed = seams.Seams && this->Options.Mode != AllQuadMode::KeepTriangles;
    if (distributed)
    {
      // A seam edge that either side splits is split on both.
      ShareSeamSplits(seams, this->Split);
      if (this->OddOnlyAmongCandidates())
      {
        this->AddFacesOnSplitSeams();
      }
    }
    // (c) No hanging node: the first half of the step's progress.
    if (this->Options.Mode == AllQuadMode::Conforming)
    {
      TJoinResult paths;
      StepRange progress(this->Report.GetMonitor(), 0.0, 0.5);
      const std::int32_t* seamOf = distributed ? seams.SeamOf->data() : nullptr;
      // On a piece, the far searches wait: a search for a partner that its group of quads does
      // not have (it has no boundary of its own, and an odd number of odd quads) would cover the
      // whole group before it failed.
      const std::vector<vtkIdType>* candidates =
        this->OddOnlyAmongCandidates() ? &this->OddCandidates : nullptr;
      bool done = MakeSplitSidesEven(this->Faces, this->Split, paths, progress.Get(),
        this->Options.PathsAlongStrips, seamOf, !distributed, candidates);
      // No path may end on a seam: where groups of quads are left with odd quads, those with an
      // odd number are joined across seams, then the paths completed. (A path leaves odd only
      // quads that were, and a seam split makes odd only the quads on its edge: the candidates
      // and the quads with a split seam side still hold every odd quad.)
      if (distributed && seams.Seams->GetCommunicator().AnyRank(paths.NumberOfUnresolvedQuads > 0))
      {
        this->Output.NumberOfSeamSplits =
          EvenSeamParity(seams, this->Faces, this->Split, candidates);
        if (candidates)
        {
          this->AddFacesOnSplitSeams();
        }
        const vtkIdType strips = paths.NumberOfStripPaths;
        done = MakeSplitSidesEven(this->Faces, this->Split, paths, progress.Get(),
                 this->Options.PathsAlongStrips, seamOf, true, candidates) &&
          done;
        paths.NumberOfStripPaths += strips;
      }
      std::vector<vtkIdType>().swap(this->OddCandidates);
      this->Output.NumberOfUnresolvedQuads = paths.NumberOfUnresolvedQuads;
      this->Output.NumberOfStripPaths = paths.NumberOfStripPaths;
      if (!done)
      {
        return;
      }
    }
    if (this->Report(0.5))
    {
      this->EmitCells();
      this->MarkHangingNodes();
    }
    if (distributed)
    {
      this->MarkSeamHangingNodes();
    }
  }

private:
  bool IsUsable(vtkIdType t) const { return !this->Options.Usable || this->Options.Usable[t]; }
  const double* P(vtkIdType id) const { return this->Points + 3 * id; }

  // Whether the T-join paths are told that only OddCandidates can be odd (the faces across the
  // forced splits and, on a distributed piece, those with a seam side split): in Conforming mode
  // (the only one that lays paths), unless a non-manifold edge (whose other faces no twin leads
  // to) can be split.
  bool OddOnlyAmongCandidates() const
  {
    return this->Options.Mode == AllQuadMode::Conforming &&
      this->Topology.NumberOfNonManifoldEdges == 0;
  }

  // On a distributed piece, after ShareSeamSplits: the quads with a split seam side (split on
  // this side, or by the piece across) may be odd too. (Without the list the T-join step looked
  // at every quad: on the second half of Gmsh's million-triangle frontal square stage 2 took
  // 0.030 s, with it 0.027 s.)
  void AddFacesOnSplitSeams()
  {
    const LargeVector<std::int32_t>& seamOf = *this->Options.Seams.SeamOf;
    for (vtkIdType h = 0; h < 3 * this->Topology.NumberOfTriangles; ++h)
    {
      if (this->Topology.Twin[h] < 0)
      {
        const vtkIdType e = this->Topology.EdgeOf[h];
        if (seamOf[e] >= 0 && this->Split[e] && this->Faces.IsQuad(TriangleOf(h)))
        {
          this->OddCandidates.push_back(this->Faces.FaceOf(TriangleOf(h)));
        }
      }
    }
  }

  // (a) The triangles stage 1 left isolated are the ones divided (unless stage 2 is off).
  void MarkDividedTriangles()
  {
    if (this->Options.Mode == AllQuadMode::KeepTriangles)
    {
      return;
    }
    for (vtkIdType t = 0; t < this->Topology.NumberOfTriangles; ++t)
    {
      if (!this->Faces.IsQuad(t) && this->IsUsable(t))
      {
        this->Divided[t] = 1;
        ++this->Output.NumberOfDividedTriangles;
      }
    }
  }

  // (b) The edges that must get a midpoint: those of divided triangles, and in SubdivideAll mode
  // those of every quad too.
  void MarkForcedSplits()
  {
    const bool all = this->Options.Mode == AllQuadMode::SubdivideAll;
    const bool collect = this->OddOnlyAmongCandidates();
    for (vtkIdType t = 0; t < this->Topology.NumberOfTriangles; ++t)
    {
      if (this->Divided[t] || (all && this->Faces.IsQuad(t) && this->Faces.FaceOf(t) == t))
      {
        vtkIdType sides[4];
        const int count = this->Faces.Sides(t, sides);
        for (int i = 0; i < count; ++i)
        {
          this->Split[this->Topology.EdgeOf[sides[i]]] = 1;
          const vtkIdType twin = this->Topology.Twin[sides[i]];
          if (collect && twin >= 0)
          {
            this->OddCandidates.push_back(this->Faces.FaceOf(TriangleOf(twin)));
          }
        }
      }
    }
  }

  vtkIdType AddPoint(int count, const vtkIdType* ids, const double* weights, vtkIdType triangle)
  {
    NewPoint p;
    p.NumberOfIds = count;
    p.Triangle = triangle;
    for (int i = 0; i < 3; ++i)
    {
      p.Ids[i] = i < count ? ids[i] : -1;
      p.Weights[i] = i < count ? weights[i] : 0.0;
    }
    this->Output.NewPoints.push_back(p);
    return this->NumberOfPoints + static_cast<vtkIdType>(this->Output.NewPoints.size()) - 1;
  }

  vtkIdType GetMidpoint(vtkIdType h)
  {
    const vtkIdType e = this->Topology.EdgeOf[h];
    if (this->Midpoint[e] < 0)
    {
      const vtkIdType ids[2] = { HalfEdgeStart(this->Tris, h), HalfEdgeEnd(this->Tris, h) };
      const double weights[2] = { 0.5, 0.5 };
      this->Midpoint[e] = static_cast<std::int32_t>(
        this->AddPoint(2, ids, weights, TriangleOf(h)) - this->NumberOfPoints);
      this->MidpointSides.push_back(h);
      if (this->Topology.GetNumberOfUses(e) == 1)
      {
        ++this->Output.NumberOfBoundaryPoints;
      }
    }
    return this->NumberOfPoints + this->Midpoint[e];
  }

  void AddCell(
    int count, const vtkIdType* ids, vtkIdType parent, vtkIdType partner, CellOrigin origin)
  {
    this->Output.Connectivity.append(ids, count);
    this->Output.Offsets.push_back(static_cast<vtkIdType>(this->Output.Connectivity.size()));
    this->Output.Parent.push_back(parent);
    this->Output.Partner.push_back(partner);
    this->Output.Origin.push_back(origin);
  }

  // The paper's division: interior point (incentre or centroid) joined to the edge midpoints.
  void EmitDividedTriangle(vtkIdType t)
  {
    const vtkIdType* c = this->Tris + 3 * t;
    double weights[3];
    DividedTriangleWeights(this->Points, c, this->Options.Interior, weights);
    const vtkIdType interior = this->AddPoint(3, c, weights, t);
    const vtkIdType m[3] = { this->GetMidpoint(3 * t), this->GetMidpoint(3 * t + 1),
      this->GetMidpoint(3 * t + 2) };
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType quad[4] = { c[i], m[i], interior, m[(i + 2) % 3] };
      this->AddCell(4, quad, t, -1, DividedTriangle);
    }
    this->Consumed[t] = 1;
  }

  // A quad whole, or cut along its split sides by its template.
  void EmitQuad(vtkIdType t)
  {
    const vtkIdType u = this->Faces.MateOf(t);
    const vtkIdType h = this->Faces.PairEdge(t);
    vtkIdType corners[4], sides[4];
    QuadCorners(this->Tris, this->Topology, h, corners);
    const int mask = this->Masks.empty() ? 0 : this->Masks[t];
    if (mask == 0)
    {
      this->AddCell(4, corners, t, u, JoinedPair);
      return;
    }
    this->Faces.Sides(t, sides);

    std::vector<LocalQuad> pieces = QuadTemplate(mask);
    vtkIdType ids[10];
    double pos[10][3];
    for (int i = 0; i < 4; ++i)
    {
      ids[i] = corners[i];
      std::copy(this->P(corners[i]), this->P(corners[i]) + 3, pos[i]);
      ids[4 + i] = -1;
      if (mask & (1 << i))
      {
        ids[4 + i] = this->GetMidpoint(sides[i]);
        for (int k = 0; k < 3; ++k)
        {
          pos[4 + i][k] = 0.5 * (pos[i][k] + this->P(corners[(i + 1) % 4])[k]);
        }
      }
    }
    // The pieces are scored about the pair's mean normal, folds against the feature angle.
    double nt[3], nu[3];
    const vtkIdType* tp = this->Tris + 3 * t;
    const vtkIdType* up = this->Tris + 3 * u;
    TriangleNormal(this->P(tp[0]), this->P(tp[1]), this->P(tp[2]), nt);
    TriangleNormal(this->P(up[0]), this->P(up[1]), this->P(up[2]), nu);
    const double normal[3] = { nt[0] + nu[0], nt[1] + nu[1], nt[2] + nu[2] };
    const double cosFeature = this->CosFeature;
    double worst = 1.0; // the worst piece's score (tqGeometry.h's FaceScore)
    if (pieces.size() > 2)
    {
      // The interior point, in one of the pair's triangles (on the input surface).
      double weights[3];
      const int triangle = PlaceQuadInterior(pieces, normal, cosFeature, pos, weights);
      const int c[3] = { triangle == 0 ? 0 : 2, triangle == 0 ? 1 : 3, triangle == 0 ? 2 : 0 };
      for (int k = 0; k < 3; ++k)
      {
        pos[InteriorCorner][k] =
          weights[0] * pos[c[0]][k] + weights[1] * pos[c[1]][k] + weights[2] * pos[c[2]][k];
      }
      worst = WorstPieceScore(pieces, normal, cosFeature, pos);
      const vtkIdType cornerIds[3] = { corners[c[0]], corners[c[1]], corners[c[2]] };
      ids[InteriorCorner] = this->AddPoint(
        3, cornerIds, weights, triangle == 0 ? TriangleOf(h) : TriangleOf(this->Topology.Twin[h]));
    }
    else if ((worst = WorstPieceScore(pieces, normal, cosFeature, pos)) < 0.0)
    {
      // The cut across straddles the fold and gives an invalid piece: cut along the fold
      // instead (two more pieces, two points on the removed diagonal), when that is better.
      const std::vector<LocalQuad> along = FoldFollowingTemplate(mask);
      double fractions[2];
      const double alongWorst = PlaceDiagonalPoints(along, normal, cosFeature, pos, fractions);
      if (alongWorst > worst)
      {
        worst = alongWorst;
        pieces = along;
        const vtkIdType diagonal[2] = { corners[0], corners[2] };
        for (int p = 0; p < 2; ++p)
        {
          const double weights[2] = { 1.0 - fractions[p], fractions[p] };
          ids[DiagonalCorner0 + p] = this->AddPoint(2, diagonal, weights, TriangleOf(h));
        }
      }
    }
    for (const LocalQuad& q : pieces)
    {
      const vtkIdType quad[4] = { ids[q[0]], ids[q[1]], ids[q[2]], ids[q[3]] };
      this->AddCell(4, quad, t, u, SplitQuad);
    }
    this->Consumed[t] = 1;
    ++this->Output.NumberOfSplitQuads;
    if (worst < 0.0)
    {
      this->Output.InvalidPairs.push_back(t); // no valid cut: the driver undoes the pair
    }
  }

  // The split sides quad t is cut along, or 0 when it is output whole: no split side, stage 2
  // off, hanging nodes kept (that mode), or an odd number that could not be resolved.
  int CutSides(vtkIdType t) const
  {
    const int mask = this->Split.empty() ? 0 : this->Faces.SplitMask(t, this->Split);
    return HasOddSplitSides(mask) || this->Options.Mode == AllQuadMode::HangingNodes ? 0 : mask;
  }

  // Each quad's cut sides (CutSides) into Masks, for the quads with a split side only: they are
  // found from the half-edges whose edge is split, in one pass over the edge ids in half-edge
  // order, 64 at a time (few edges are split, and nearby half-edges have nearby edge ids). Asking
  // every quad for its sides' edges read them far apart: on Gmsh's 4-million-triangle torus,
  // which has 2 divided triangles, stage 2 took 0.092-0.099 s that way and 0.071 s this way (the
  // pass 0.005 s), the conforming conversion 0.980-0.991 -> 0.966 s.
  void FindCutQuads()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    AssignLarge<unsigned char>(this->Masks, n, 0);
    const std::int32_t* edgeOf = this->Topology.EdgeOf.data();
    const unsigned char* split = this->Split.data();
    constexpr vtkIdType Block = 64;
    for (vtkIdType first = 0; first < 3 * n; first += Block)
    {
      const vtkIdType last = std::min(first + Block, 3 * n);
      unsigned char any = 0;
      for (vtkIdType h = first; h < last; ++h)
      {
        any |= split[edgeOf[h]];
      }
      for (vtkIdType h = first; any && h < last; ++h)
      {
        const vtkIdType f = this->Faces.FaceOf(TriangleOf(h));
        if (split[edgeOf[h]] && this->Faces.IsQuad(f))
        {
          this->Masks[f] = static_cast<unsigned char>(this->CutSides(f));
        }
      }
    }
  }

  // (d) The output cells, face by face in the order of their lowest triangle id.
  void EmitCells()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    // The faces by their first triangle, listed without a branch, and every later pass over the
    // faces taken from the list: a triangle is its face's first or not about as often as not, and
    // branching on it for every triangle mispredicted. (Gmsh's million-triangle frontal square:
    // stage 2 quad-dominant 0.0162 -> 0.0113 s, conforming 0.0246 -> 0.0127 s; the torus
    // conforming 0.028 -> 0.014 s.) Counted first, so that the list takes its length only: it is
    // at the conversion's peak of memory, with the output's arrays.
    vtkIdType faces = 0, quads = 0;
    for (vtkIdType t = 0; t < n; ++t)
    {
      const vtkIdType m = this->Faces.MateOf(t);
      const vtkIdType first = (m < 0) | (t < m);
      faces += first;
      quads += first & (m >= 0);
    }
    ReserveLarge(this->FirstOfFace, faces + 1);
    this->FirstOfFace.resize(faces + 1); // (one more: a triangle that is not first is written
                                         // past the faces listed so far)
    std::int32_t* list = this->FirstOfFace.data();
    for (vtkIdType t = 0, k = 0; t < n; ++t)
    {
      const vtkIdType m = this->Faces.MateOf(t);
      list[k] = static_cast<std::int32_t>(t);
      k += (m < 0) | (t < m);
    }
    // Count the cells, so that the output arrays are allocated once, at their size; each quad's
    // cut sides kept for the output (found again there, they took about 0.004 s more of the
    // million-triangle grid's conforming conversion). Where no side is split (Keep Triangles, or
    // no triangle divided and so no path laid: the repair left none) each face is one cell, and
    // no quad's sides are read for a mask that could only be 0.
    vtkIdType cells = faces, corners = 3 * faces + quads;
    if (std::any_of(this->Split.begin(), this->Split.end(), [](unsigned char s) { return s != 0; }))
    {
      this->FindCutQuads();
      cells = corners = 0;
      for (vtkIdType k = 0; k < faces; ++k)
      {
        const vtkIdType t = list[k];
        const bool quad = this->Faces.IsQuad(t);
        const int mask = quad ? this->Masks[t] : 0;
        const vtkIdType pieces = quad ? NumberOfPieces(mask) : (this->Divided[t] ? 3 : 1);
        cells += pieces;
        corners += quad || this->Divided[t] ? 4 * pieces : 3;
      }
    }
    this->Output.Offsets.reserve(cells + 1);
    this->Output.Connectivity.reserve(corners);
    ReserveLarge(this->Output.Parent, cells);
    ReserveLarge(this->Output.Partner, cells);
    ReserveLarge(this->Output.Origin, cells);
    for (vtkIdType k = 0; k < faces; ++k)
    {
      if ((k & 0x3FFF) == 0 && !this->Report(0.5 + 0.5 * k / faces))
      {
        return;
      }
      // The corners of a quad's other triangle (the face's higher one), asked for a few faces
      // ahead (see Prefetch): the mate is a neighbour, often a row of the mesh away in memory.
      if (k + PrefetchDistance < faces)
      {
        const vtkIdType ahead = list[k + PrefetchDistance];
        Prefetch(this->Tris + 3 * std::max(ahead, this->Faces.MateOf(ahead)));
      }
      const vtkIdType t = list[k];
      if (this->Faces.IsQuad(t))
      {
        this->EmitQuad(t);
      }
      else if (this->Divided[t])
      {
        this->EmitDividedTriangle(t);
      }
      else
      {
        this->AddCell(3, this->Tris + 3 * t, t, -1, KeptTriangle);
      }
    }
    LargeVector<std::int32_t>().swap(this->FirstOfFace);
  }

  // (e) A midpoint is a hanging node when a face on its edge was output without it.
  void MarkHangingNodes()
  {
    this->Output.Hanging.assign(this->Output.NewPoints.size(), 0);
    if (this->Output.NewPoints.empty())
    {
      return;
    }
    auto mark = [&](vtkIdType h)
    {
      const vtkIdType midpoint = this->Midpoint[this->Topology.EdgeOf[h]];
      if (midpoint >= 0 && !this->Consumed[this->Faces.FaceOf(TriangleOf(h))])
      {
        unsigned char& hanging = this->Output.Hanging[midpoint];
        this->Output.NumberOfHangingNodes += hanging ? 0 : 1;
        hanging = 1;
      }
    };
    if (this->Topology.NumberOfNonManifoldEdges == 0)
    {
      // The faces on each midpoint's edge: the side it was made on, and its twin (a pass over
      // every half-edge took 0.002 s of the million-triangle grid's 1,360 new points).
      for (const vtkIdType h : this->MidpointSides)
      {
        mark(h);
        if (this->Topology.Twin[h] >= 0)
        {
          mark(this->Topology.Twin[h]);
        }
      }
      return;
    }
    // (A non-manifold edge's other faces are found only by looking at every half-edge.)
    const vtkIdType numberOfHalfEdges = 3 * this->Topology.NumberOfTriangles;
    for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
    {
      mark(h);
    }
  }

  // (e) across the seams: a midpoint on a seam edge is a hanging node when the other side
  // outputs no point there.
  void MarkSeamHangingNodes()
  {
    const LargeVector<std::int32_t>& seamOf = *this->Options.Seams.SeamOf;
    LargeVector<unsigned char> has(seamOf.size(), 0);
    const vtkIdType numberOfHalfEdges = 3 * this->Topology.NumberOfTriangles;
    for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
    {
      if (this->Topology.Twin[h] >= 0)
      {
        continue; // (a seam edge is on the piece's boundary)
      }
      const vtkIdType e = this->Topology.EdgeOf[h];
      if (seamOf[e] >= 0 && this->Midpoint[e] >= 0 &&
        this->Consumed[this->Faces.FaceOf(TriangleOf(h))])
      {
        has[e] = 1;
      }
    }
    const LargeVector<unsigned char> missing = SeamPointsMissingElsewhere(this->Options.Seams, has);
    this->Output.Hanging.resize(this->Output.NewPoints.size(), 0); // (an aborted build)
    for (size_t e = 0; e < missing.size(); ++e)
    {
      if (missing[e] && !this->Output.Hanging[this->Midpoint[e]])
      {
        this->Output.Hanging[this->Midpoint[e]] = 1;
        ++this->Output.NumberOfHangingNodes;
      }
    }
  }

  const double* Points;
  vtkIdType NumberOfPoints;
  const vtkIdType* Tris;
  const MeshTopology& Topology;
  const QuadFaces Faces;
  const AllQuadOptions& Options;
  AllQuadMesh& Output;
  ProgressReport Report;   // progress of the whole step
  const double CosFeature; // cos(FeatureAngle): the fold a piece may have

  std::vector<unsigned char> Split;      // per edge: gets a midpoint
  LargeVector<std::int32_t> Midpoint;    // per edge: its midpoint's index in NewPoints, or -1
  LargeVector<unsigned char> Divided;    // per triangle: an isolated triangle being divided
  LargeVector<unsigned char> Consumed;   // per face: output with its split sides' midpoints
  LargeVector<unsigned char> Masks;      // per quad: the sides it is cut along (see CutSides)
  LargeVector<std::int32_t> FirstOfFace; // the faces by their first triangle (EmitCells)
  // The faces that can be odd: across the edges forced to split, and with a split seam side.
  std::vector<vtkIdType> OddCandidates;
  LargeVector<vtkIdType> MidpointSides; // per edge midpoint: the side it was made on
};
} // namespace

//------------------------------------------------------------------------------
void BuildAllQuadMesh(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
  const MeshTopology& topology, const LargeVector<vtkIdType>& mate, const AllQuadOptions& options,
  AllQuadMesh& output, Monitor* monitor)
{
  AllQuadBuilder(points, numberOfPoints, tris, topology, mate, options, output, monitor).Run();
}

} // namespace tritoquad
