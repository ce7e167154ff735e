#include "tqSmoothing.h"

#include "tqGeometry.h" // MinimumCornerSine, TriangleNormal

#include "vtkMath.h"     // Pi
#include "vtkSMPTools.h" // the colours' passes

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tritoquad
{
namespace
{
// A walk crosses at most this many input triangles (a move is a fraction of a face's size).
constexpr int MaximumCrossings = 32;
// A point on a wall keeps this fraction of a wall edge from the edge's ends.
constexpr double CurveMargin = 0.05;
// An input point on a wall slides along it only where it is straight: a turn whose sine is
// below this (so the wall's curve stays exactly the same).
constexpr double StraightWallSine = 1e-6;
// A walk that meets a wall stops this fraction of the way to it.
constexpr double WallBackOff = 0.9;
// The compass search about the best candidate: this many step sizes in AllPoints mode (the
// quality mode), one in NewPoints mode (the default, kept cheap); in AllPoints mode a point that
// nothing improved yet tries halved steps down to FinestCompassLevel.
constexpr int CompassLevels = 2;
constexpr int FinestCompassLevel = 4;
// A move must raise the mean score of the faces around the point by more than this.
constexpr double MeanTolerance = 1e-4;
// AllPoints mode's group steps: a point moves at most GroupMove of its mean side length; a move
// that breaks the rules is halved at most GroupHalvings times, then undone; a step is kept when
// the faces' summed shortfall falls by more than GroupTolerance of it, and tried GroupTries
// times (the common multiple of the moves a quarter each time); it lengthens no face's ratio of
// longest to shortest side by more than GroupStretch. Beyond the passes the one-point moves
// left, the steps go on while each lowers the summed shortfall by GroupGain of it.
constexpr double GroupMove = 0.25;
constexpr int GroupHalvings = 6;
constexpr double GroupTolerance = 1e-6;
constexpr int GroupTries = 2;
constexpr double GroupStretch = 1.25;
constexpr double GroupGain = 0.003;

// What a face of score q costs a move: its shortfall cubed, which pays more for raising a poor
// face than for polishing a good one (an invalid face: 100 times its violation more).
inline double FaceShortfall(double q)
{
  const double shortfall = 1.0 - q;
  return q < 0.0 ? 1.0 - 100.0 * q : shortfall * shortfall * shortfall;
}

inline void Subtract(const double* a, const double* b, double* r)
{
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
inline double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void Cross(const double* a, const double* b, double* r)
{
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

// Where a movable point is. Free: on input triangle Tri at barycentric B. On a wall: in a chart
// along one or two wall edges from input point Base, U in [Low, High]: U >= 0 towards Plus,
// U < 0 towards Minus (an input point on a wall is at U = 0 between its two wall edges; a new
// point on a wall edge stays inside that edge).
struct Place
{
  vtkIdType Tri = -1;
  double B[3] = { 0.0, 0.0, 0.0 };
  bool OnWall = false;
  vtkIdType Base = -1, Plus = -1, Minus = -1;
  double U = 0.0, Low = 0.0, High = 0.0;
};

// A face's score and validity for the moves around one point.
struct LocalScore
{
  double Minimum = 1.0;
  double Mean = 0.0;
  double Shortfall = 0.0; // the mean of (1 - score)^3 (invalid faces: 100 |score| more)
  bool Floors = true;     // every face at least min(its score before the stage, QualityFloor)
};

class Smoother
{
public:
  Smoother(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
    const MeshTopology& topology, const SmoothingOptions& options, AllQuadMesh& mesh)
    : Points(points)
    , NumberOfPoints(numberOfPoints)
    , Tris(tris)
    , Topology(topology)
    , Options(options)
    , Mesh(mesh)
    , CosFeature(std::cos(options.FeatureAngle * vtkMath::Pi() / 180.0))
  {
  }

  // (a) The walls, found when a walk or a point first needs them (a pure function of the input,
  // so threads that find one at once store the same value).
  void PrepareWalls()
  {
    // (A LargeVector: in a std::vector, from malloc, the 3 bytes per triangle were written to
    // fresh 4 KiB pages, 6.6 ms at a million triangles.)
    this->WallState = LargeVector<std::atomic<unsigned char>>(3 * this->Topology.NumberOfTriangles);
  }

  // (b) Which points may move and where each is: new points always (hanging nodes excepted),
  // input points in AllPoints mode unless they are wall corners, pinned, or on unusable
  // triangles.
  void FindMovablePoints()
  {
    const vtkIdType numberOfNew = static_cast<vtkIdType>(this->Mesh.NewPoints.size());
    const vtkIdType total = this->NumberOfPoints + numberOfNew;
    const bool all = this->Options.Mode == Smoothing::AllPoints;
    // Slots for the points that may move: all of them, or the new ones only.
    this->SlotBase = all ? 0 : this->NumberOfPoints;
    this->Slot.assign(total - this->SlotBase, -1);
    LargeVector<unsigned char> pinned(total, 0);
    const vtkIdType cells = this->Mesh.GetNumberOfCells();
    if (all)
    {
      this->ClassifyInputPoints(pinned);
    }
    // Hanging nodes stay on their neighbour's straight side, so they and its ends do not move.
    for (vtkIdType k = 0; k < numberOfNew; ++k)
    {
      const NewPoint& np = this->Mesh.NewPoints[k];
      const bool onSeam = this->Options.SeamPoints && np.NumberOfIds == 2 &&
        this->Options.SeamPoints[np.Ids[0]] && this->Options.SeamPoints[np.Ids[1]];
      if (this->Mesh.Hanging[k] || np.Triangle < 0 || onSeam)
      {
        pinned[this->NumberOfPoints + k] = 1;
        for (int j = 0; this->Mesh.Hanging[k] && j < np.NumberOfIds; ++j)
        {
          pinned[np.Ids[j]] = 1;
        }
      }
    }
    // The faces the stage may change: all of them in AllPoints mode; otherwise those with a
    // new point (the only points that move). Found in one pass over the cells' origins (only
    // the corners of cells that can have an added point, HasInputCornersOnly, are read), so that
    // the rest of the set-up costs what moves, not the mesh (a half of Gmsh's million-triangle
    // square has one divided triangle and 250 thousand quads). Only the points that may move have a
    // slot. (With a slot per output point and every cell's corners read, the speed benchmark's
    // million-triangle grids took 0.024-0.027 s of smoothing for their 1,360 new points, now
    // 0.019-0.022 s.)
    this->Candidates.clear();
    for (vtkIdType c = 0; c < cells; ++c)
    {
      if (!all && HasInputCornersOnly(static_cast<CellOrigin>(this->Mesh.Origin[c])))
      {
        continue;
      }
      bool candidate = all;
      for (vtkIdType i = this->Mesh.Offsets[c]; !candidate && i < this->Mesh.Offsets[c + 1]; ++i)
      {
        candidate = this->Mesh.Connectivity[i] >= this->NumberOfPoints;
      }
      if (candidate)
      {
        this->Candidates.push_back(c);
      }
    }
    // A kept unusable triangle is not scored: its corners stay.
    for (const vtkIdType c : this->Candidates)
    {
      if (!this->IsUsable(this->Mesh.Parent[c]))
      {
        for (vtkIdType i = this->Mesh.Offsets[c]; i < this->Mesh.Offsets[c + 1]; ++i)
        {
          pinned[this->Mesh.Connectivity[i]] = 1;
        }
      }
    }
    // The movable points in id order, each with its place.
    for (const vtkIdType c : this->Candidates)
    {
      for (vtkIdType i = this->Mesh.Offsets[c]; i < this->Mesh.Offsets[c + 1]; ++i)
      {
        const vtkIdType id = this->Mesh.Connectivity[i];
        if (!pinned[id] && (id >= this->NumberOfPoints || all))
        {
          this->Slot[id - this->SlotBase] = 0;
        }
      }
    }
    for (vtkIdType id = all ? 0 : this->NumberOfPoints; id < total; ++id)
    {
      vtkIdType& slot = this->Slot[id - this->SlotBase];
      if (slot < 0)
      {
        continue;
      }
      Place place;
      if (!(id < this->NumberOfPoints
              ? this->InputPlace(id, place)
              : this->NewPlace(this->Mesh.NewPoints[id - this->NumberOfPoints], place)))
      {
        slot = -1;
        continue;
      }
      slot = static_cast<vtkIdType>(this->Ids.size());
      this->Ids.push_back(id);
      this->Places.push_back(place);
    }
    // Where the points are now, computed as the output computes them (a point that does not move
    // keeps exactly its coordinates).
    this->X.resize(3 * this->Ids.size());
    for (size_t m = 0; m < this->Ids.size(); ++m)
    {
      const vtkIdType id = this->Ids[m];
      if (id < this->NumberOfPoints)
      {
        std::copy(this->P(id), this->P(id) + 3, &this->X[3 * m]);
      }
      else
      {
        EvaluatePoint(
          this->Mesh.NewPoints[id - this->NumberOfPoints], this->Points, &this->X[3 * m]);
        this->Round(&this->X[3 * m]);
      }
    }
    // Fixed new points' coordinates, for the faces' corners.
    this->NewX.resize(3 * numberOfNew);
    for (vtkIdType k = 0; k < numberOfNew; ++k)
    {
      EvaluatePoint(this->Mesh.NewPoints[k], this->Points, &this->NewX[3 * k]);
      this->Round(&this->NewX[3 * k]);
    }
  }

  // (c) Each movable point's faces (a compressed list), each face's score before the stage, and
  // the colours: greedily the smallest not used by a point sharing a face.
  void BuildFacesAndColours()
  {
    const size_t movable = this->Ids.size();
    this->FaceStart.assign(movable + 1, 0);
    for (const vtkIdType c : this->Candidates)
    {
      for (vtkIdType i = this->Mesh.Offsets[c]; i < this->Mesh.Offsets[c + 1]; ++i)
      {
        const vtkIdType m = this->SlotOf(this->Mesh.Connectivity[i]);
        if (m >= 0)
        {
          ++this->FaceStart[m + 1];
        }
      }
    }
    for (size_t m = 0; m < movable; ++m)
    {
      this->FaceStart[m + 1] += this->FaceStart[m];
    }
    this->FaceList.resize(this->FaceStart[movable]);
    LargeVector<vtkIdType> fill(this->FaceStart.begin(), this->FaceStart.end() - 1);
    for (const vtkIdType c : this->Candidates)
    {
      for (vtkIdType i = this->Mesh.Offsets[c]; i < this->Mesh.Offsets[c + 1]; ++i)
      {
        const vtkIdType m = this->SlotOf(this->Mesh.Connectivity[i]);
        if (m >= 0)
        {
          this->FaceList[fill[m]++] = c;
        }
      }
    }
    // Colours.
    LargeVector<int> colour(movable, -1);
    LargeVector<int> seen;
    int colours = 0;
    for (size_t m = 0; m < movable; ++m)
    {
      seen.clear();
      for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
      {
        const vtkIdType f = this->FaceList[j];
        for (vtkIdType i = this->Mesh.Offsets[f]; i < this->Mesh.Offsets[f + 1]; ++i)
        {
          const vtkIdType other = this->SlotOf(this->Mesh.Connectivity[i]);
          if (other >= 0 && colour[other] >= 0)
          {
            seen.push_back(colour[other]);
          }
        }
      }
      std::sort(seen.begin(), seen.end());
      int free = 0;
      for (int s : seen)
      {
        free += s == free ? 1 : 0;
      }
      colour[m] = free;
      colours = std::max(colours, free + 1);
    }
    this->ColourStart.assign(colours + 1, 0);
    for (size_t m = 0; m < movable; ++m)
    {
      ++this->ColourStart[colour[m] + 1];
    }
    for (int c = 0; c < colours; ++c)
    {
      this->ColourStart[c + 1] += this->ColourStart[c];
    }
    this->ByColour.resize(movable);
    LargeVector<vtkIdType> next(this->ColourStart.begin(), this->ColourStart.end() - 1);
    for (size_t m = 0; m < movable; ++m)
    {
      this->ByColour[next[colour[m]]++] = static_cast<vtkIdType>(m);
    }
  }

  // (d) The passes: every colour in turn, its points in parallel. Returns false when stopped.
  bool Run(
    int iterations, ProgressReport& report, int& passes, int& groupSteps, vtkIdType& movedPoints)
  {
    // A point is tried again only when it or a point of its faces moved since its last try
    // (steps counted as pass * colours + colour: the same on every backend).
    const size_t movable = this->Ids.size();
    const int colours = static_cast<int>(this->ColourStart.size()) - 1;
    LargeVector<int> movedAt(movable, -1), triedAt(movable, -1);
    passes = 0;
    const bool all = this->Options.Mode == Smoothing::AllPoints;
    const double share = all ? 0.5 : 1.0; // of the progress: the rest for the group steps
    for (int it = 0; it < iterations; ++it)
    {
      std::atomic<vtkIdType> accepted(0);
      for (int c = 0; c < colours; ++c)
      {
        const int step = it * colours + c;
        vtkSMPTools::For(this->ColourStart[c], this->ColourStart[c + 1],
          [&](vtkIdType begin, vtkIdType end)
          {
            vtkIdType count = 0;
            for (vtkIdType i = begin; i < end; ++i)
            {
              const vtkIdType m = this->ByColour[i];
              if (it > 0 && movedAt[m] != triedAt[m] &&
                !this->NeighbourMovedSince(m, triedAt[m], movedAt))
              {
                continue;
              }
              triedAt[m] = step;
              if (this->Move(m))
              {
                movedAt[m] = step;
                ++count;
              }
            }
            accepted += count;
          });
      }
      ++passes;
      if (!report(share * (it + 1) / iterations))
      {
        return false;
      }
      if (accepted.load() == 0)
      {
        break;
      }
    }
    // AllPoints: then steps that move all the points together.
    groupSteps = 0;
    if (all &&
      !this->GroupSteps(
        iterations, iterations - passes, passes * colours, movedAt, share, report, groupSteps))
    {
      return false;
    }
    movedPoints = 0;
    this->HasMoved.assign(movable, 0);
    for (size_t m = 0; m < movable; ++m)
    {
      this->HasMoved[m] = movedAt[m] >= 0 ? 1 : 0;
      movedPoints += this->HasMoved[m];
    }
    return true;
  }

  // (d2) AllPoints mode: steps that move all the points together, after the one-point passes.
  // Where every point alone is at its best a group can still gain: on a structured surface (the
  // torus's rings of isosceles trapezoids) a point moved alone bends the rows through it more than
  // it straightens its own faces, while whole rings moved towards the tube's equators improve
  // every trapezoid. A step moves every movable point down the gradient of its faces' squared
  // corner cosines (Gradient), by the same multiple of its squared side length for all (at most
  // GroupMove of its side length). Then, round after round, each move that breaks the one-point
  // rule (a face around the point below the worst of them before the step, or below its floor),
  // raises the shortfall of the point's own faces, or stretches a face (GroupStretch) is halved,
  // and after GroupHalvings halvings undone; the step is kept if the faces' summed shortfall
  // fell, else tried again with a quarter of the common multiple. The same on every backend:
  // each round's moves and checks read the positions the round before left. At most steps of
  // them; past the leftSteps the one-point passes left unused, only while a step lowers the
  // summed shortfall by GroupGain of it (on scattered meshes, whose passes keep moving points, one
  // or two steps). Returns false when stopped.
  bool GroupSteps(int steps, int leftSteps, int firstStep, LargeVector<int>& movedAt, double share,
    ProgressReport& report, int& keptSteps)
  {
    const vtkIdType movable = this->NumberOfMovable();
    const vtkIdType faces = static_cast<vtkIdType>(this->Changeable.size());
    LargeVector<double> scores(faces), delta(3 * movable), normals(3 * movable), ratio(movable),
      worst(movable), local(movable), by(movable), stretchBound(faces);
    LargeVector<double> oldX;
    LargeVector<Place> oldPlaces;
    LargeVector<unsigned char> moving(movable), halvings(movable), broken(movable);
    LargeVector<vtkIdType> check, next, touched;
    this->ScoreFaces(faces, nullptr, scores);
    // The steps stretch no face much: angles alone would trade its shape for its corners (on the
    // torus, rings crowded at the tube's equators).
    vtkSMPTools::For(0, faces,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          stretchBound[i] = GroupStretch * GroupStretch * this->Stretch(this->Changeable[i]);
        }
      });
    // Point m moved by(m) delta from where the step started, along the surface.
    auto place = [&](vtkIdType m)
    {
      const double* here = &oldX[3 * m];
      if (by[m] == 0.0)
      {
        std::copy(here, here + 3, &this->X[3 * m]); // exactly where it was
        this->Places[m] = oldPlaces[m];
        moving[m] = 0;
        return;
      }
      const double d[3] = { by[m] * delta[3 * m], by[m] * delta[3 * m + 1],
        by[m] * delta[3 * m + 2] };
      const double to[3] = { here[0] + d[0], here[1] + d[1], here[2] + d[2] };
      const Place p = oldPlaces[m].OnWall ? this->Slide(oldPlaces[m], to)
                                          : this->WalkAlong(oldPlaces[m], d, &normals[3 * m]);
      double* x = &this->X[3 * m];
      this->Evaluate(p, x);
      this->Places[m] = p;
      moving[m] = x[0] != here[0] || x[1] != here[1] || x[2] != here[2];
    };
    for (int step = 0; step < steps; ++step)
    {
      // The gradient at every point and the worst face around it.
      vtkSMPTools::For(0, movable,
        [&](vtkIdType begin, vtkIdType end)
        {
          for (vtkIdType m = begin; m < end; ++m)
          {
            double g[3], scale;
            this->Gradient(m, g, scale, &normals[3 * m]);
            worst[m] = this->WorstAround(m, scores);
            local[m] = this->ShortfallAround(m, scores);
            for (int k = 0; k < 3; ++k)
            {
              delta[3 * m + k] = -scale * scale * g[k];
            }
            ratio[m] = scale > 0.0 ? std::sqrt(Dot(&delta[3 * m], &delta[3 * m])) / scale : 0.0;
          }
        });
      // The common multiple from the larger moves but not the largest (a few points where the
      // faces kink would hold back all the others).
      LargeVector<double> sorted;
      for (const double r : ratio)
      {
        if (r > 0.0)
        {
          sorted.push_back(r);
        }
      }
      const double objective = Shortfall(scores);
      if (sorted.empty() || objective == 0.0)
      {
        break;
      }
      auto at = sorted.begin() + static_cast<std::ptrdiff_t>(0.9 * (sorted.size() - 1));
      std::nth_element(sorted.begin(), at, sorted.end());
      oldX = this->X;
      oldPlaces = this->Places;
      bool kept = false;
      double after = objective;
      double t = GroupMove / *at;
      for (int tries = 0; tries < GroupTries && !kept; ++tries, t *= 0.25)
      {
        // Every point moved (by at most GroupMove of its side length).
        vtkSMPTools::For(0, movable,
          [&](vtkIdType begin, vtkIdType end)
          {
            for (vtkIdType m = begin; m < end; ++m)
            {
              by[m] = ratio[m] > 0.0 ? std::min(t, GroupMove / ratio[m]) : 0.0;
              halvings[m] = 0;
              place(m);
            }
          });
        this->ScoreFaces(faces, nullptr, scores);
        // The moves that break the rule halved, then undone, until none does: first every
        // point is checked, then the moving points of the faces that changed.
        check.clear();
        for (vtkIdType m = 0; m < movable; ++m)
        {
          check.push_back(m);
        }
        while (!check.empty())
        {
          const vtkIdType count = static_cast<vtkIdType>(check.size());
          vtkSMPTools::For(0, count,
            [&](vtkIdType begin, vtkIdType end)
            {
              for (vtkIdType i = begin; i < end; ++i)
              {
                const vtkIdType m = check[i];
                broken[m] = moving[m] &&
                    (!this->KeepsTheRule(m, worst[m], scores, stretchBound) ||
                      this->ShortfallAround(m, scores) > local[m])
                  ? 1
                  : 0;
              }
            });
          next.clear();
          for (const vtkIdType m : check)
          {
            if (broken[m])
            {
              next.push_back(m);
            }
          }
          if (next.empty())
          {
            break;
          }
          // Halved or back where they were (each point by itself: no two share a slot).
          vtkSMPTools::For(0, static_cast<vtkIdType>(next.size()),
            [&](vtkIdType begin, vtkIdType end)
            {
              for (vtkIdType i = begin; i < end; ++i)
              {
                const vtkIdType m = next[i];
                by[m] = ++halvings[m] > GroupHalvings ? 0.0 : 0.5 * by[m];
                place(m);
                broken[m] = 0;
              }
            });
          // Their faces scored again; the moving points of those faces checked again.
          touched.clear();
          for (const vtkIdType m : next)
          {
            for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
            {
              touched.push_back(this->FaceSlot[j]);
            }
          }
          std::sort(touched.begin(), touched.end());
          touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
          this->ScoreFaces(static_cast<vtkIdType>(touched.size()), touched.data(), scores);
          check.clear();
          for (const vtkIdType slot : touched)
          {
            const vtkIdType f = this->Changeable[slot];
            for (vtkIdType i = this->Mesh.Offsets[f]; i < this->Mesh.Offsets[f + 1]; ++i)
            {
              const vtkIdType other = this->SlotOf(this->Mesh.Connectivity[i]);
              if (other >= 0 && moving[other])
              {
                check.push_back(other);
              }
            }
          }
          std::sort(check.begin(), check.end());
          check.erase(std::unique(check.begin(), check.end()), check.end());
        }
        const bool any = std::find(moving.begin(), moving.end(), 1) != moving.end();
        after = Shortfall(scores);
        kept = any && after < objective * (1.0 - GroupTolerance);
        if (!kept)
        {
          this->X = oldX;
          this->Places = oldPlaces;
        }
      }
      if (!kept)
      {
        this->ScoreFaces(faces, nullptr, scores); // as they were
        break;
      }
      ++keptSteps;
      for (vtkIdType m = 0; m < movable; ++m)
      {
        movedAt[m] = moving[m] ? firstStep + step : movedAt[m];
      }
      if (!report(share + (1.0 - share) * (step + 1) / steps))
      {
        return false;
      }
      if (step + 1 >= leftSteps && after > objective * (1.0 - GroupGain))
      {
        break; // past the passes the one-point moves left, only while the steps pay well
      }
    }
    return true;
  }

  // The scores of the changeable faces in slots (count of them; all when slots is null).
  void ScoreFaces(vtkIdType count, const vtkIdType* slots, LargeVector<double>& scores) const
  {
    vtkSMPTools::For(0, count,
      [&](vtkIdType first, vtkIdType last)
      {
        for (vtkIdType i = first; i < last; ++i)
        {
          const vtkIdType slot = slots ? slots[i] : i;
          scores[slot] = this->Score(this->Changeable[slot], slot);
        }
      });
  }

  // The faces' summed shortfall, as a one-point move weighs it (in slot order: the same sum on
  // every backend).
  static double Shortfall(const LargeVector<double>& scores)
  {
    double sum = 0.0;
    for (const double q : scores)
    {
      sum += FaceShortfall(q);
    }
    return sum;
  }

  double ShortfallAround(vtkIdType m, const LargeVector<double>& scores) const
  {
    double sum = 0.0;
    for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
    {
      sum += FaceShortfall(scores[this->FaceSlot[j]]);
    }
    return sum;
  }

  double WorstAround(vtkIdType m, const LargeVector<double>& scores) const
  {
    double worst = 1.0;
    for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
    {
      worst = std::min(worst, scores[this->FaceSlot[j]]);
    }
    return worst;
  }

  // The one-point rule at m after a group step: no face around it below the worst of them
  // before, every face at least its floor.
  bool KeepsTheRule(vtkIdType m, double worstBefore, const LargeVector<double>& scores,
    const LargeVector<double>& stretchBound) const
  {
    for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
    {
      const vtkIdType slot = this->FaceSlot[j];
      const double q = scores[slot];
      if (q < worstBefore || q < std::min<double>(this->FaceScoreBefore[slot], QualityFloor) ||
        this->Stretch(this->FaceList[j]) > stretchBound[slot])
      {
        return false;
      }
    }
    return true;
  }

  // Face f's longest side over its shortest, squared.
  double Stretch(vtkIdType f) const
  {
    const vtkIdType first = this->Mesh.Offsets[f];
    const int count = static_cast<int>(this->Mesh.Offsets[f + 1] - first);
    double longest = 0.0, shortest = -1.0;
    for (int i = 0; i < count; ++i)
    {
      double side[3];
      Subtract(this->Position(this->Mesh.Connectivity[first + (i + 1) % count]),
        this->Position(this->Mesh.Connectivity[first + i]), side);
      const double l = Dot(side, side);
      longest = std::max(longest, l);
      shortest = shortest < 0.0 ? l : std::min(shortest, l);
    }
    return shortest > 0.0 ? longest / shortest : std::numeric_limits<double>::max();
  }

  // d taken into the plane of input triangle t: along normal when one is given (and not almost
  // in the plane), else straight across. False when t is degenerate.
  bool AlongNormalIntoPlane(
    vtkIdType t, const double d[3], const double* normal, double in[3]) const
  {
    const vtkIdType* c = this->Tris + 3 * t;
    double ab[3], ac[3], n[3];
    Subtract(this->P(c[1]), this->P(c[0]), ab);
    Subtract(this->P(c[2]), this->P(c[0]), ac);
    Cross(ab, ac, n);
    const double nn = Dot(n, n);
    if (nn == 0.0)
    {
      return false;
    }
    const double along = normal ? Dot(normal, n) : 0.0;
    const bool vertical = along > 0.5 * std::sqrt(nn);
    const double off = vertical ? Dot(d, n) / along : Dot(d, n) / nn;
    for (int k = 0; k < 3; ++k)
    {
      in[k] = d[k] - off * (vertical ? normal[k] : n[k]);
    }
    return true;
  }

  // A free point's walk by d, a move along the plane with the given normal: d is first taken
  // into the plane of the input triangle it starts in along that normal, not across the plane,
  // so that it keeps its direction along the surface (taken straight across, the part of d that
  // leaves the triangle's plane, often the larger on a curved surface, would turn into a part
  // sideways: a ring of points moved along a tube would also turn about it).
  Place WalkAlong(const Place& start, const double d[3], const double normal[3]) const
  {
    double in[3];
    const Place p = this->FanTriangleTowards(start, d, normal, in);
    return this->Walk(p, in);
  }

  // Face f's first entry in the connectivity, its number of corners, and which of them id is.
  struct FaceCorner
  {
    vtkIdType First;
    int Count, Index;
  };
  FaceCorner CornerIn(vtkIdType f, vtkIdType id) const
  {
    FaceCorner c{ this->Mesh.Offsets[f],
      static_cast<int>(this->Mesh.Offsets[f + 1] - this->Mesh.Offsets[f]), 0 };
    while (c.Index < c.Count && this->Mesh.Connectivity[c.First + c.Index] != id)
    {
      ++c.Index;
    }
    return c;
  }

  // The gradient at movable point m of its faces' summed squared corner cosines, less the
  // ideal's (0 for a quad, 1/2 for a triangle): a smooth stand-in for eta, which only sees each
  // face's worst corner. Also the mean length of the sides from m.
  void Gradient(vtkIdType m, double g[3], double& scale, double normal[3]) const
  {
    g[0] = g[1] = g[2] = 0.0;
    scale = 0.0;
    const vtkIdType id = this->Ids[m];
    const vtkIdType begin = this->FaceStart[m], end = this->FaceStart[m + 1];
    for (vtkIdType j = begin; j < end; ++j)
    {
      const FaceCorner at = this->CornerIn(this->FaceList[j], id);
      const vtkIdType first = at.First;
      const int count = at.Count, i = at.Index;
      const double ideal = count == 4 ? 0.0 : 0.5;
      // The corners m moves: its own and its two neighbours' (a triangle's three).
      for (int k = -1; k <= 1; ++k)
      {
        const int corner = (i + k + count) % count;
        const double* p = this->Position(this->Mesh.Connectivity[first + corner]);
        const double* a =
          this->Position(this->Mesh.Connectivity[first + (corner + count - 1) % count]);
        const double* b = this->Position(this->Mesh.Connectivity[first + (corner + 1) % count]);
        double u[3], w[3];
        Subtract(a, p, u);
        Subtract(b, p, w);
        const double lu = std::sqrt(Dot(u, u)), lw = std::sqrt(Dot(w, w));
        if (lu == 0.0 || lw == 0.0)
        {
          continue;
        }
        for (int q = 0; q < 3; ++q)
        {
          u[q] /= lu;
          w[q] /= lw;
        }
        const double c = Dot(u, w);
        const double weight = 2.0 * (c - ideal);
        for (int q = 0; q < 3; ++q)
        {
          // d c / d a and d c / d b; d c / d p is minus their sum.
          const double da = (w[q] - c * u[q]) / lu, db = (u[q] - c * w[q]) / lw;
          g[q] += weight * (k == 0 ? -(da + db) : (k == 1 ? da : db));
        }
        if (k == 1)
        {
          scale += lu; // the side from m to its next corner
        }
      }
    }
    scale = end > begin ? scale / (end - begin) : 0.0;
    // Only its part along the surface: about the mean of its faces' own normals (for a quad the
    // cross product of its diagonals; not the input triangles', which a diagonal cuts unevenly,
    // so that a point on a mirror plane of its faces moves in that plane).
    normal[0] = normal[1] = normal[2] = 0.0;
    for (vtkIdType j = begin; j < end; ++j)
    {
      const vtkIdType f = this->FaceList[j];
      const vtkIdType first = this->Mesh.Offsets[f];
      const int count = static_cast<int>(this->Mesh.Offsets[f + 1] - first);
      const double* x0 = this->Position(this->Mesh.Connectivity[first]);
      const double* x1 = this->Position(this->Mesh.Connectivity[first + 1]);
      const double* x2 = this->Position(this->Mesh.Connectivity[first + 2]);
      const double* x3 = count == 4 ? this->Position(this->Mesh.Connectivity[first + 3]) : x0;
      double d0[3], d1[3], n[3];
      Subtract(x2, x0, d0);
      Subtract(x3, x1, d1);
      Cross(d0, d1, n);
      double reference[3];
      this->CachedReference(this->FaceSlot[j], reference);
      const double length = std::sqrt(Dot(n, n)) * (Dot(n, reference) < 0.0 ? -1.0 : 1.0);
      for (int q = 0; length != 0.0 && q < 3; ++q)
      {
        normal[q] += n[q] / length;
      }
    }
    const double length = std::sqrt(Dot(normal, normal));
    for (int q = 0; q < 3; ++q)
    {
      normal[q] = length > 0.0 ? normal[q] / length : 0.0;
    }
    const double across = Dot(g, normal);
    for (int q = 0; q < 3; ++q)
    {
      g[q] -= across * normal[q];
    }
  }

  bool NeighbourMovedSince(vtkIdType m, int step, const LargeVector<int>& movedAt) const
  {
    for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
    {
      const vtkIdType f = this->FaceList[j];
      for (vtkIdType i = this->Mesh.Offsets[f]; i < this->Mesh.Offsets[f + 1]; ++i)
      {
        const vtkIdType other = this->SlotOf(this->Mesh.Connectivity[i]);
        if (other >= 0 && movedAt[other] > step)
        {
          return true;
        }
      }
    }
    return false;
  }

  // (e) The moved points as weighted sums of input points.
  void WriteBack(std::vector<MovedPoint>& movedInput)
  {
    movedInput.clear();
    for (size_t m = 0; m < this->Ids.size(); ++m)
    {
      if (m >= this->HasMoved.size() || !this->HasMoved[m])
      {
        continue; // not moved: its point stays as the conversion made it
      }
      const Place& p = this->Places[m];
      NewPoint np;
      if (p.OnWall)
      {
        const double u = std::abs(p.U);
        np.NumberOfIds = 2;
        np.Ids[0] = p.Base;
        np.Ids[1] = p.U >= 0.0 ? p.Plus : p.Minus;
        np.Ids[2] = -1;
        np.Weights[0] = 1.0 - u;
        np.Weights[1] = u;
        np.Weights[2] = 0.0;
        np.Triangle = -1;
      }
      else
      {
        np.NumberOfIds = 3;
        for (int j = 0; j < 3; ++j)
        {
          np.Ids[j] = this->Tris[3 * p.Tri + j];
          np.Weights[j] = p.B[j];
        }
        np.Triangle = p.Tri;
      }
      const vtkIdType id = this->Ids[m];
      if (id >= this->NumberOfPoints)
      {
        this->Mesh.NewPoints[id - this->NumberOfPoints] = np;
      }
      else if (this->Moved(m))
      {
        movedInput.push_back(MovedPoint{ id, np });
      }
    }
  }

  // The faces the stage can change (those around a movable point), their reference normals (kept
  // in single precision: they only tell which way a face must turn) and their scores now (into
  // FaceScoreBefore): the floors of the moves and the report. The other faces are never scored.
  void ScoreChangeableFaces()
  {
    // (FaceList holds only candidates, and the candidates are in id order.)
    LargeVector<unsigned char> changeable(this->Mesh.GetNumberOfCells(), 0);
    for (const vtkIdType f : this->FaceList)
    {
      changeable[f] = 1;
    }
    this->Changeable.clear();
    for (const vtkIdType f : this->Candidates)
    {
      if (changeable[f])
      {
        this->Changeable.push_back(f);
      }
    }
    // Per face around a movable point, its place among the changeable faces, whose reference
    // normals and scores are stored compactly (not one per output cell).
    this->FaceSlot.resize(this->FaceList.size());
    for (size_t j = 0; j < this->FaceList.size(); ++j)
    {
      this->FaceSlot[j] = static_cast<std::int32_t>(
        std::lower_bound(this->Changeable.begin(), this->Changeable.end(), this->FaceList[j]) -
        this->Changeable.begin());
    }
    const vtkIdType count = static_cast<vtkIdType>(this->Changeable.size());
    this->FaceScoreBefore.resize(count);
    this->FaceReference.resize(3 * count);
    vtkSMPTools::For(0, count,
      [this](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          const vtkIdType f = this->Changeable[i];
          double reference[3];
          this->Reference(f, reference);
          for (int k = 0; k < 3; ++k)
          {
            this->FaceReference[3 * i + k] = static_cast<float>(reference[k]);
          }
          const double score = this->Score(f, i);
          float rounded = static_cast<float>(score);
          if (rounded > score)
          {
            rounded = std::nextafter(rounded, -2.0f);
          }
          this->FaceScoreBefore[i] = rounded;
        }
      });
  }

  // The changeable faces' scores before the passes, and after them.
  LargeVector<float> ScoresBefore() const
  {
    LargeVector<float> before(this->Changeable.size());
    for (size_t i = 0; i < this->Changeable.size(); ++i)
    {
      before[i] = this->FaceScoreBefore[i];
    }
    return before;
  }
  LargeVector<float> ScoresAfter() const
  {
    LargeVector<float> after(this->Changeable.size());
    for (size_t i = 0; i < this->Changeable.size(); ++i)
    {
      after[i] = static_cast<float>(this->Score(this->Changeable[i], i));
    }
    return after;
  }

  // The mean and worst eta (0 when invalid) of the changeable quads, and how many are invalid,
  // from their scores (in the order of Changeable).
  void Measure(
    const LargeVector<float>& scores, double& mean, double& minimum, vtkIdType& invalid) const
  {
    double total = 0.0;
    vtkIdType count = 0;
    minimum = 1.0;
    invalid = 0;
    for (size_t i = 0; i < scores.size(); ++i)
    {
      const vtkIdType f = this->Changeable[i];
      if (this->Mesh.Offsets[f + 1] - this->Mesh.Offsets[f] != 4)
      {
        continue;
      }
      const double s = scores[i];
      total += std::max(0.0, s);
      minimum = std::min(minimum, std::max(0.0, s));
      ++count;
      invalid += s < 0.0 ? 1 : 0;
    }
    mean = count > 0 ? total / count : 0.0;
    minimum = count > 0 ? minimum : 0.0;
  }

  vtkIdType NumberOfMovable() const { return static_cast<vtkIdType>(this->Ids.size()); }

private:
  bool IsUsable(vtkIdType t) const { return !this->Options.Usable || this->Options.Usable[t]; }
  const double* P(vtkIdType id) const { return this->Points + 3 * id; }

  // Output point id -> movable index or -1.
  vtkIdType SlotOf(vtkIdType id) const
  {
    return id < this->SlotBase ? -1 : this->Slot[id - this->SlotBase];
  }

  // A point's coordinates now.
  const double* Position(vtkIdType id) const
  {
    const vtkIdType m = this->SlotOf(id);
    if (m >= 0)
    {
      return &this->X[3 * m];
    }
    return id < this->NumberOfPoints ? this->P(id) : &this->NewX[3 * (id - this->NumberOfPoints)];
  }

  bool Moved(size_t m) const
  {
    const vtkIdType id = this->Ids[m];
    const double* x = &this->X[3 * m];
    return id >= this->NumberOfPoints || x[0] != this->P(id)[0] || x[1] != this->P(id)[1] ||
      x[2] != this->P(id)[2];
  }

  bool IsWall(vtkIdType h) const
  {
    unsigned char state = this->WallState[h].load(std::memory_order_relaxed);
    if (state == 0)
    {
      state = this->FindWall(h) ? 2 : 1;
      this->WallState[h].store(state, std::memory_order_relaxed);
    }
    return state == 2;
  }

  // Half-edge h is a wall: the walks do not cross it and points on it slide along it.
  bool FindWall(vtkIdType h) const
  {
    const vtkIdType twin = this->Topology.Twin[h];
    if (twin < 0 || HalfEdgeStart(this->Tris, twin) != HalfEdgeEnd(this->Tris, h))
    {
      return true; // boundary, non-manifold, or neighbours of opposite orientation
    }
    const vtkIdType t = TriangleOf(h), u = TriangleOf(twin);
    if (!this->IsUsable(t) || !this->IsUsable(u))
    {
      return true;
    }
    if (this->Options.RegionLabels &&
      this->Options.RegionLabels[t] != this->Options.RegionLabels[u])
    {
      return true;
    }
    double nt[3], nu[3];
    const vtkIdType* a = this->Tris + 3 * t;
    const vtkIdType* b = this->Tris + 3 * u;
    TriangleNormal(this->P(a[0]), this->P(a[1]), this->P(a[2]), nt);
    TriangleNormal(this->P(b[0]), this->P(b[1]), this->P(b[2]), nu);
    return Dot(nt, nu) < this->CosFeature;
  }

  // AllPoints: an input point on exactly two walls that meet in a straight line slides along
  // them; other wall points (ends, branches, any turn), points of non-manifold edges and of
  // unusable triangles are pinned.
  void ClassifyInputPoints(LargeVector<unsigned char>& pinned)
  {
    this->WallCount.assign(this->NumberOfPoints, 0);
    this->WallEnds.assign(2 * this->NumberOfPoints, -1);
    this->AnyTriangle.assign(this->NumberOfPoints, -1);
    const vtkIdType n = this->Topology.NumberOfTriangles;
    auto addWall = [&](vtkIdType v, vtkIdType w)
    {
      if (this->WallCount[v] < 2)
      {
        this->WallEnds[2 * v + this->WallCount[v]] = w;
      }
      this->WallCount[v] = static_cast<unsigned char>(std::min(this->WallCount[v] + 1, 255));
    };
    for (vtkIdType h = 0; h < 3 * n; ++h)
    {
      const vtkIdType a = HalfEdgeStart(this->Tris, h), b = HalfEdgeEnd(this->Tris, h);
      if (this->AnyTriangle[a] < 0)
      {
        this->AnyTriangle[a] = TriangleOf(h);
      }
      if (!this->IsUsable(TriangleOf(h)))
      {
        pinned[a] = pinned[b] = 1;
      }
      const vtkIdType twin = this->Topology.Twin[h];
      if (twin >= 0 && twin < h && HalfEdgeStart(this->Tris, twin) == b)
      {
        continue; // a manifold edge: counted once, from its other half
      }
      if (this->IsWall(h))
      {
        addWall(a, b);
        addWall(b, a);
      }
    }
    for (vtkIdType v = 0; v < this->NumberOfPoints; ++v)
    {
      if ((this->Options.PinnedPoints && this->Options.PinnedPoints[v]) ||
        (this->Options.SeamPoints && this->Options.SeamPoints[v]))
      {
        pinned[v] = 1;
      }
      const int walls = this->WallCount[v];
      if (walls == 0)
      {
        continue;
      }
      if (walls != 2)
      {
        pinned[v] = 1; // an end or a branch
        continue;
      }
      double in[3], out[3];
      Subtract(this->P(v), this->P(this->WallEnds[2 * v]), in);
      Subtract(this->P(this->WallEnds[2 * v + 1]), this->P(v), out);
      const double lengths = std::sqrt(Dot(in, in) * Dot(out, out));
      double turn[3];
      Cross(in, out, turn);
      if (lengths == 0.0 || Dot(in, out) <= 0.0 ||
        Dot(turn, turn) > StraightWallSine * StraightWallSine * lengths * lengths)
      {
        pinned[v] = 1; // the wall turns here: moving the point would change its curve
      }
    }
  }

  bool InputPlace(vtkIdType v, Place& place) const
  {
    if (this->WallCount[v] == 2)
    {
      place.OnWall = true;
      place.Base = v;
      place.Plus = this->WallEnds[2 * v];
      place.Minus = this->WallEnds[2 * v + 1];
      place.U = 0.0;
      place.Low = -(1.0 - CurveMargin);
      place.High = 1.0 - CurveMargin;
      return true;
    }
    const vtkIdType t = this->AnyTriangle[v];
    if (t < 0)
    {
      return false;
    }
    place.Tri = t;
    for (int j = 0; j < 3; ++j)
    {
      place.B[j] = this->Tris[3 * t + j] == v ? 1.0 : 0.0;
    }
    return true;
  }

  bool NewPlace(const NewPoint& np, Place& place) const
  {
    const vtkIdType t = np.Triangle;
    const vtkIdType* c = this->Tris + 3 * t;
    if (np.NumberOfIds == 2)
    {
      // A midpoint: on a wall it slides inside its edge.
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType a = c[k], b = c[(k + 1) % 3];
        if ((a == np.Ids[0] && b == np.Ids[1]) || (a == np.Ids[1] && b == np.Ids[0]))
        {
          if (this->IsWall(3 * t + k))
          {
            place.OnWall = true;
            place.Base = np.Ids[0];
            place.Plus = np.Ids[1];
            place.U = np.Weights[1];
            place.Low = CurveMargin;
            place.High = 1.0 - CurveMargin;
            return true;
          }
        }
      }
    }
    place.Tri = t;
    for (int j = 0; j < 3; ++j)
    {
      place.B[j] = 0.0;
      for (int i = 0; i < np.NumberOfIds; ++i)
      {
        place.B[j] += np.Ids[i] == c[j] ? np.Weights[i] : 0.0;
      }
    }
    return true;
  }

  void Evaluate(const Place& p, double x[3]) const
  {
    if (p.OnWall)
    {
      const double u = std::abs(p.U);
      const double* a = this->P(p.Base);
      const double* b = this->P(p.U >= 0.0 ? p.Plus : p.Minus);
      for (int k = 0; k < 3; ++k)
      {
        x[k] = (1.0 - u) * a[k] + u * b[k];
      }
    }
    else
    {
      const vtkIdType* c = this->Tris + 3 * p.Tri;
      for (int k = 0; k < 3; ++k)
      {
        x[k] = p.B[0] * this->P(c[0])[k] + p.B[1] * this->P(c[1])[k] + p.B[2] * this->P(c[2])[k];
      }
    }
    this->Round(x);
  }

  // Points the output stores in single precision are scored as stored.
  void Round(double x[3]) const
  {
    if (this->Options.SinglePrecision)
    {
      for (int k = 0; k < 3; ++k)
      {
        // Through a volatile: GCC 12 at -O3 dropped the plain double-float-double round trip here.
        volatile float stored = static_cast<float>(x[k]);
        x[k] = stored;
      }
    }
  }

  // A point on a wall goes to the nearest point of its chart to target.
  Place Slide(Place p, const double target[3]) const
  {
    double best = -1.0;
    double bestU = p.U;
    for (int side = 0; side < 2; ++side)
    {
      const vtkIdType end = side == 0 ? p.Plus : p.Minus;
      if (end < 0)
      {
        continue;
      }
      double e[3], d[3];
      Subtract(this->P(end), this->P(p.Base), e);
      Subtract(target, this->P(p.Base), d);
      const double ee = Dot(e, e);
      if (ee == 0.0)
      {
        continue;
      }
      double u = std::max(0.0, std::min(1.0, Dot(d, e) / ee));
      u = side == 0 ? std::min(p.High, std::max(p.Low, u)) : std::max(p.Low, std::min(0.0, -u));
      const double a = std::abs(u);
      double r[3];
      for (int k = 0; k < 3; ++k)
      {
        r[k] = (1.0 - a) * this->P(p.Base)[k] + a * this->P(end)[k] - target[k];
      }
      const double dist = Dot(r, r);
      if (best < 0.0 || dist < best)
      {
        best = dist;
        bestU = u;
      }
    }
    p.U = bestU;
    return p;
  }

  // A free point at an input point (a corner of its triangle) starts its walk in the triangle of
  // the fan around that point whose corner holds direction d (in that triangle's plane): crossing
  // the fan's edges from another triangle would turn d about each of them, and could send the
  // point far from where d points. Unchanged when it is not at a corner or no triangle holds d.
  // d is taken into a triangle's plane along normal when one is given (AlongNormalIntoPlane);
  // in, when given, receives it so taken into the returned place's triangle.
  Place FanTriangleTowards(
    const Place& p, const double d[3], const double* normal = nullptr, double* in = nullptr) const
  {
    double inPlane[3];
    in = in ? in : inPlane;
    // The point stays where it is: d taken into its own triangle's plane (d itself where that
    // triangle is degenerate, where the walk does not move).
    auto unchanged = [&]()
    {
      if (!this->AlongNormalIntoPlane(p.Tri, d, normal, in))
      {
        std::copy(d, d + 3, in);
      }
      return p;
    };
    int j = 0;
    while (j < 3 && p.B[j] != 1.0)
    {
      ++j;
    }
    if (j == 3)
    {
      return unchanged();
    }
    const vtkIdType v = this->Tris[3 * p.Tri + j];
    vtkIdType t = p.Tri;
    for (int around = 0; around < MaximumCrossings; ++around)
    {
      const vtkIdType* c = this->Tris + 3 * t;
      const double* a = this->P(c[j]);
      double ab[3], ac[3], n[3], side[3];
      Subtract(this->P(c[(j + 1) % 3]), a, ab);
      Subtract(this->P(c[(j + 2) % 3]), a, ac);
      Cross(ab, ac, n);
      // (Along a side, within rounding, counts as inside: the two triangles of that side
      // could otherwise both refuse d.)
      double e[3];
      if (!this->AlongNormalIntoPlane(t, d, normal, e))
      {
        break;
      }
      const double dd = std::sqrt(Dot(e, e) * Dot(n, n));
      if (dd == 0.0)
      {
        break;
      }
      Cross(ab, e, side);
      const double first = Dot(side, n) / (dd * std::sqrt(Dot(ab, ab)));
      Cross(e, ac, side);
      const double second = Dot(side, n) / (dd * std::sqrt(Dot(ac, ac)));
      if (first >= -1e-9 && second >= -1e-9 && Dot(e, ab) + Dot(e, ac) > 0.0)
      {
        Place q;
        q.Tri = t;
        q.B[j] = 1.0;
        std::copy(e, e + 3, in);
        return q;
      }
      // The next triangle around v: across the side that ends at v.
      const vtkIdType twin = this->Topology.Twin[3 * t + (j + 2) % 3];
      if (twin < 0 || HalfEdgeStart(this->Tris, twin) != v || TriangleOf(twin) == p.Tri)
      {
        break;
      }
      t = TriangleOf(twin);
      j = static_cast<int>(twin % 3);
    }
    return unchanged();
  }

  // A free point walks by displacement d over the input triangles: straight in each (d in its
  // plane), the rest of d turned about the edge it crosses into the next triangle's plane; it
  // stops short of a wall, and after MaximumCrossings triangles.
  Place Walk(Place p, const double displacement[3]) const
  {
    double d[3] = { displacement[0], displacement[1], displacement[2] };
    p = this->FanTriangleTowards(p, d);
    for (int crossing = 0; crossing <= MaximumCrossings; ++crossing)
    {
      const vtkIdType* c = this->Tris + 3 * p.Tri;
      const double *A = this->P(c[0]), *B = this->P(c[1]), *C = this->P(c[2]);
      double ab[3], ac[3], n[3];
      Subtract(B, A, ab);
      Subtract(C, A, ac);
      Cross(ab, ac, n);
      const double nn = Dot(n, n);
      if (nn == 0.0)
      {
        return p;
      }
      const double off = Dot(d, n) / nn;
      for (int k = 0; k < 3; ++k)
      {
        d[k] -= off * n[k];
      }
      // The rates of the barycentric weights along d.
      double cb[3], ac2[3], w[3], rate[3];
      Subtract(C, B, cb);
      Cross(cb, d, w);
      rate[0] = Dot(w, n) / nn;
      Subtract(A, C, ac2);
      Cross(ac2, d, w);
      rate[1] = Dot(w, n) / nn;
      rate[2] = -rate[0] - rate[1];
      double s = 1.0;
      int exit = -1;
      for (int i = 0; i < 3; ++i)
      {
        if (rate[i] < 0.0)
        {
          const double si = -p.B[i] / rate[i];
          if (si < s)
          {
            s = si;
            exit = i;
          }
        }
      }
      const double start[3] = { p.B[0], p.B[1], p.B[2] };
      auto advance = [&](double by)
      {
        double sum = 0.0;
        for (int i = 0; i < 3; ++i)
        {
          p.B[i] = std::max(0.0, start[i] + by * rate[i]);
          sum += p.B[i];
        }
        for (int i = 0; i < 3; ++i)
        {
          p.B[i] /= sum;
        }
      };
      advance(s);
      if (exit < 0)
      {
        return p;
      }
      p.B[exit] = 0.0;
      // The edge opposite corner exit is half-edge (exit+1)%3.
      const int k = (exit + 1) % 3;
      const vtkIdType h = 3 * p.Tri + k;
      if (this->IsWall(h))
      {
        advance(WallBackOff * s);
        return p;
      }
      const vtkIdType twin = this->Topology.Twin[h];
      const vtkIdType u = TriangleOf(twin);
      const int j = static_cast<int>(twin % 3);
      // The rest of the move, turned about the edge into u's plane.
      double rest[3], e[3];
      for (int q = 0; q < 3; ++q)
      {
        rest[q] = (1.0 - s) * d[q];
      }
      Subtract(this->P(HalfEdgeEnd(this->Tris, h)), this->P(HalfEdgeStart(this->Tris, h)), e);
      const double el = std::sqrt(Dot(e, e));
      for (int q = 0; q < 3; ++q)
      {
        e[q] /= el;
      }
      const double along = Dot(rest, e);
      double perpendicular[3];
      for (int q = 0; q < 3; ++q)
      {
        perpendicular[q] = rest[q] - along * e[q];
      }
      const double across = std::sqrt(Dot(perpendicular, perpendicular));
      double inward[3];
      Subtract(
        this->P(this->Tris[3 * u + (j + 2) % 3]), this->P(HalfEdgeStart(this->Tris, twin)), inward);
      const double ie = Dot(inward, e);
      for (int q = 0; q < 3; ++q)
      {
        inward[q] -= ie * e[q];
      }
      const double il = std::sqrt(Dot(inward, inward));
      for (int q = 0; q < 3; ++q)
      {
        d[q] = along * e[q] + (il > 0.0 ? across * inward[q] / il : 0.0);
      }
      // twin runs from h's end (corner (k+1)%3 of t) to h's start (corner k).
      Place next;
      next.Tri = u;
      next.B[j] = p.B[(k + 1) % 3];
      next.B[(j + 1) % 3] = p.B[k];
      next.B[(j + 2) % 3] = 0.0;
      p = next;
    }
    return p;
  }

  // The reference normal of the changeable face in place slot (FaceSlot) as
  // ScoreChangeableFaces stored it.
  void CachedReference(vtkIdType slot, double reference[3]) const
  {
    for (int k = 0; k < 3; ++k)
    {
      reference[k] = this->FaceReference[3 * slot + k];
    }
  }

  // The reference normal of face f: the input triangles it came from.
  void Reference(vtkIdType f, double reference[3]) const
  {
    const vtkIdType* a = this->Tris + 3 * this->Mesh.Parent[f];
    TriangleNormal(this->P(a[0]), this->P(a[1]), this->P(a[2]), reference);
    const vtkIdType partner = this->Mesh.Partner[f];
    if (partner >= 0)
    {
      double other[3];
      const vtkIdType* b = this->Tris + 3 * partner;
      TriangleNormal(this->P(b[0]), this->P(b[1]), this->P(b[2]), other);
      for (int k = 0; k < 3; ++k)
      {
        reference[k] += other[k];
      }
    }
  }

  // The score of face f, the changeable face in place slot.
  double Score(vtkIdType f, vtkIdType slot) const
  {
    double reference[3];
    this->CachedReference(slot, reference);
    return this->ScoreWith(f, reference);
  }

  double ScoreWith(vtkIdType f, const double reference[3]) const
  {
    const vtkIdType begin = this->Mesh.Offsets[f];
    const int count = static_cast<int>(this->Mesh.Offsets[f + 1] - begin);
    const double* x[4] = { nullptr, nullptr, nullptr, nullptr };
    for (int i = 0; i < count; ++i)
    {
      x[i] = this->Position(this->Mesh.Connectivity[begin + i]);
    }
    return FaceScore(count, x, reference, this->CosFeature);
  }

  // The faces around movable point m scored. Given the move's standards (Try), it stops at the
  // first face that already fails them, leaving s partial, and returns false: a face below its
  // floor or below worstBefore, or (when best's faces are all valid) a shortfall summed so far
  // that can only grow to at least best's (the terms are not negative, and adding one never
  // lowers a rounded sum). Rejected moves cost a fraction of their faces' scores; kept ones,
  // whose faces are all scored, get the same figures as without the standards, and keep every
  // floor with no face below worstBefore (what remains to check is Better, for invalid bests).
  bool Around(
    vtkIdType m, LocalScore& s, const LocalScore* best = nullptr, double worstBefore = 0.0) const
  {
    s = LocalScore();
    const vtkIdType begin = this->FaceStart[m], end = this->FaceStart[m + 1];
    const bool byShortfall = best && best->Minimum >= 0.0;
    const double shortfallLimit = byShortfall ? best->Shortfall - MeanTolerance : 0.0;
    double sum = 0.0, cubed = 0.0;
    for (vtkIdType j = begin; j < end; ++j)
    {
      const vtkIdType f = this->FaceList[j], slot = this->FaceSlot[j];
      const double q = this->Score(f, slot);
      s.Minimum = std::min(s.Minimum, q);
      sum += q;
      cubed += FaceShortfall(q);
      s.Floors = s.Floors && q >= std::min<double>(this->FaceScoreBefore[slot], QualityFloor);
      if (best &&
        (!s.Floors || q < worstBefore || (byShortfall && cubed / (end - begin) >= shortfallLimit)))
      {
        return false;
      }
    }
    s.Mean = end > begin ? sum / (end - begin) : 0.0;
    s.Shortfall = end > begin ? cubed / (end - begin) : 0.0;
    return true;
  }

  // Where the faces around movable point m would like it: the mean of their parallelogram
  // points (an equilateral apex for a triangle), and the mean of its neighbours.
  void Targets(
    vtkIdType m, double parallelogram[3], double laplace[3], double& scale, double normal[3]) const
  {
    scale = 0.0;
    normal[0] = normal[1] = normal[2] = 0.0;
    const vtkIdType id = this->Ids[m];
    parallelogram[0] = parallelogram[1] = parallelogram[2] = 0.0;
    laplace[0] = laplace[1] = laplace[2] = 0.0;
    int faces = 0;
    for (vtkIdType j = this->FaceStart[m]; j < this->FaceStart[m + 1]; ++j)
    {
      const FaceCorner at = this->CornerIn(this->FaceList[j], id);
      const vtkIdType begin = at.First;
      const int count = at.Count, i = at.Index;
      const double* next = this->Position(this->Mesh.Connectivity[begin + (i + 1) % count]);
      const double* prev = this->Position(this->Mesh.Connectivity[begin + (i + count - 1) % count]);
      if (count == 4)
      {
        const double* opposite = this->Position(this->Mesh.Connectivity[begin + (i + 2) % 4]);
        for (int k = 0; k < 3; ++k)
        {
          parallelogram[k] += next[k] + prev[k] - opposite[k];
        }
      }
      else
      {
        // The apex of the equilateral triangle on prev -> next, on the face's side.
        double reference[3], side[3], out[3];
        this->CachedReference(this->FaceSlot[j], reference);
        Subtract(prev, next, side);
        Cross(reference, side, out);
        const double ol = std::sqrt(Dot(out, out));
        const double sl = std::sqrt(Dot(side, side));
        for (int k = 0; k < 3; ++k)
        {
          parallelogram[k] +=
            0.5 * (next[k] + prev[k]) + (ol > 0.0 ? 0.5 * std::sqrt(3.0) * sl * out[k] / ol : 0.0);
        }
      }
      for (int k = 0; k < 3; ++k)
      {
        laplace[k] += 0.5 * (next[k] + prev[k]);
      }
      double reference[3], side[3];
      this->CachedReference(this->FaceSlot[j], reference);
      for (int k = 0; k < 3; ++k)
      {
        normal[k] += reference[k];
      }
      const double* self = this->Position(id);
      Subtract(next, self, side);
      scale += std::sqrt(Dot(side, side));
      ++faces;
    }
    for (int k = 0; k < 3; ++k)
    {
      parallelogram[k] /= faces;
      laplace[k] /= faces;
    }
    scale /= faces;
  }

  // One move of movable point m: the best admissible candidate, if better than staying.
  // Whether the faces around a point score better by s than by best (the objective of a move).
  static bool Better(const LocalScore& s, const LocalScore& best)
  {
    // While a face is invalid the worst is raised first (then the mean); otherwise the mean
    // shortfall cubed, which pays more for raising a poor face than for polishing a good one.
    if (best.Minimum < 0.0)
    {
      return s.Minimum > best.Minimum + MeanTolerance ||
        (s.Minimum >= best.Minimum && s.Mean > best.Mean + MeanTolerance);
    }
    return s.Shortfall < best.Shortfall - MeanTolerance;
  }

  // Movable point m tried at to (from its place start at here): kept in best/bestPlace when it is
  // admissible and better.
  bool Try(vtkIdType m, const Place& start, const double here[3], const double to[3],
    const LocalScore& now, LocalScore& best, Place& bestPlace, double bestX[3])
  {
    double* x = &this->X[3 * m];
    Place place;
    if (start.OnWall)
    {
      place = this->Slide(start, to);
    }
    else
    {
      const double d[3] = { to[0] - here[0], to[1] - here[1], to[2] - here[2] };
      place = this->Walk(start, d);
    }
    this->Evaluate(place, x);
    // Never worse: the worst face around stays at least as good, every face keeps its floor.
    LocalScore s;
    if (!this->Around(m, s, &best, now.Minimum) || !Better(s, best))
    {
      return false;
    }
    best = s;
    bestPlace = place;
    std::copy(x, x + 3, bestX);
    return true;
  }

  // One move of movable point m: the best admissible candidate, if better than staying. The
  // candidates: the targets and halfway to them, then a compass search about the best so far.
  bool Move(vtkIdType m)
  {
    double* x = &this->X[3 * m];
    const double here[3] = { x[0], x[1], x[2] };
    const Place start = this->Places[m];
    LocalScore now;
    this->Around(m, now);
    double targets[2][3], scale, normal[3];
    this->Targets(m, targets[0], targets[1], scale, normal);
    LocalScore best = now;
    Place bestPlace = start;
    double bestX[3] = { here[0], here[1], here[2] };
    bool found = false;
    for (int candidate = 0; candidate < 4; ++candidate)
    {
      const double* t = targets[candidate % 2];
      const double step = candidate < 2 ? 1.0 : 0.5;
      double to[3];
      for (int k = 0; k < 3; ++k)
      {
        to[k] = here[k] + step * (t[k] - here[k]);
      }
      found = this->Try(m, start, here, to, now, best, bestPlace, bestX) || found;
    }
    // The compass: 4 directions in the tangent plane, the step halved when none is better.
    double u[3], v[3];
    u[0] = 1.0;
    u[1] = u[2] = 0.0;
    if (std::abs(normal[0]) > 0.9)
    {
      u[0] = 0.0;
      u[1] = 1.0;
    }
    Cross(normal, u, v);
    Cross(v, normal, u);
    const double lu = std::sqrt(Dot(u, u)), lv = std::sqrt(Dot(v, v));
    double step = 0.25 * scale;
    const bool all = this->Options.Mode == Smoothing::AllPoints;
    for (int level = 0; level < (all ? FinestCompassLevel : 1) && lu > 0.0 && lv > 0.0;
         ++level, step *= 0.5)
    {
      if (level >= CompassLevels && found)
      {
        break; // the finer steps only for a point nothing has improved yet
      }
      const double centre[3] = { bestX[0], bestX[1], bestX[2] };
      bool improved = false;
      for (int dir = 0; dir < 4; ++dir)
      {
        const double* e = dir < 2 ? u : v;
        const double sign = (dir % 2 == 0 ? 1.0 : -1.0) * step / (dir < 2 ? lu : lv);
        const double to[3] = { centre[0] + sign * e[0], centre[1] + sign * e[1],
          centre[2] + sign * e[2] };
        improved = this->Try(m, start, here, to, now, best, bestPlace, bestX) || improved;
      }
      found = found || improved;
    }
    // The best place, or back exactly where the point was.
    this->Places[m] = bestPlace;
    std::copy(found ? bestX : here, (found ? bestX : here) + 3, x);
    return found;
  }

  const double* Points;
  vtkIdType NumberOfPoints;
  const vtkIdType* Tris;
  const MeshTopology& Topology;
  const SmoothingOptions& Options;
  AllQuadMesh& Mesh;
  double CosFeature;

  // Output point id - SlotBase -> movable index or -1 (SlotBase: 0 in AllPoints mode, else the
  // number of input points, which never move then).
  LargeVector<vtkIdType> Slot;
  vtkIdType SlotBase = 0;
  // Per movable point: its output id, its place, its coordinates.
  LargeVector<vtkIdType> Ids;
  LargeVector<Place> Places;
  LargeVector<double> X;
  // Per movable point, after the passes: 1 when it moved.
  LargeVector<unsigned char> HasMoved;
  // The new points' coordinates before the stage (the fixed ones' for good).
  LargeVector<double> NewX;
  // Per movable point, its faces.
  LargeVector<vtkIdType> FaceStart, FaceList;
  LargeVector<std::int32_t> FaceSlot; // per FaceList entry: its place in Changeable
  // Per face, its score before the stage (a float rounded down, so that a face that did not
  // change always keeps its floor).
  LargeVector<float> FaceScoreBefore;
  // The faces that may change (see FindMovablePoints), in id order.
  LargeVector<vtkIdType> Candidates;
  // The faces around movable points, in id order.
  LargeVector<vtkIdType> Changeable;
  // Per face, the normal of the input triangles it came from.
  LargeVector<float> FaceReference;
  // Per half-edge: 0 not known yet, 1 not a wall, 2 a wall.
  mutable LargeVector<std::atomic<unsigned char>> WallState;
  // The movable points by colour.
  LargeVector<vtkIdType> ColourStart, ByColour;
  // AllPoints: per input point, its walls.
  LargeVector<unsigned char> WallCount;
  LargeVector<vtkIdType> WallEnds, AnyTriangle;
};
} // namespace

//------------------------------------------------------------------------------
bool SmoothQuadMesh(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
  const MeshTopology& topology, const SmoothingOptions& options, AllQuadMesh& mesh,
  std::vector<MovedPoint>& moved, SmoothingReport& report, Monitor* monitor)
{
  report = SmoothingReport();
  moved.clear();
  Smoother smoother(points, numberOfPoints, tris, topology, options, mesh);
  if (options.Mode == Smoothing::Off ||
    (options.Mode == Smoothing::NewPoints && mesh.NewPoints.empty()))
  {
    return true; // nothing to move
  }
  // (a) the walls, (b) what may move, (c) the faces around each and the colours, every face's
  // score before, (d) the passes, (e) the new places as weighted sums of input points.
  smoother.PrepareWalls();
  smoother.FindMovablePoints();
  report.MovablePoints = smoother.NumberOfMovable();
  if (report.MovablePoints == 0)
  {
    return true; // nothing to move (a quad-dominant output has no new point)
  }
  smoother.BuildFacesAndColours();
  smoother.ScoreChangeableFaces();
  smoother.Measure(
    smoother.ScoresBefore(), report.MeanBefore, report.MinimumBefore, report.InvalidBefore);
  ProgressReport progress(monitor);
  const bool done = smoother.Run(std::max(0, options.Iterations), progress, report.Iterations,
    report.GroupSteps, report.MovedPoints);
  smoother.Measure(
    smoother.ScoresAfter(), report.MeanAfter, report.MinimumAfter, report.InvalidAfter);
  smoother.WriteBack(moved);
  return done;
}

} // namespace tritoquad
