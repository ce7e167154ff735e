// What the leftover repair (step 4 of the method) does on given meshes: the figures of each of its
// steps, for the work on its cost (README, "Speed and memory").
//
//   tritoquad_repair [--unguided] [--breadth-first-phases] [--quad-dominant] MESH ...
//       (.vtp files of pure triangle meshes; grid:N and curved:N for the speed benchmark's planar
//       and curved grids of N triangles; --unguided: no geometry, so bounded searches and phases
//       breadth-first; --breadth-first-phases: the phases not guided towards odd cycles;
//       --quad-dominant: as the Keep Triangles mode, which does not gather the holes of closed
//       parts)
//
// Runs the steps before the repair as the driver does (tqConvert.cxx, default options: the
// renumbering for locality when the driver would do it, usable triangles, topology, scoring, the
// advancing front), then the repair three times from the front's pairing, and prints for the
// fastest run one row per step of the repair: the bounded searches from each unpaired triangle,
// then each phase of the forest of alternating trees. Per step: the triangles it started from,
// the paths found, the queue entries taken (per triangle of the mesh: the passes it made), the
// longest and the mean path (pairs swapped) and its time. The counts do not depend on the run;
// the times do. Not a test: it only prints figures.
#include "TestHelpers.h" // ToCore
#include "tqAdvancingFront.h"
#include "tqCandidatePairs.h"
#include "tqGeometry.h"
#include "tqLeftoverRepair.h"
#include "tqLocality.h"
#include "tqMemory.h"
#include "tqMeshTopology.h"
#include "tqOptions.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkXMLPolyDataReader.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace tritoquad;

namespace
{
// Runs of the repair per mesh; the fastest one is printed.
constexpr int Runs = 3;

vtkIdType CountUnpaired(const LargeVector<vtkIdType>& mate)
{
  return static_cast<vtkIdType>(std::count(mate.begin(), mate.end(), vtkIdType(-1)));
}

void PrintStep(const char* mesh, vtkIdType triangles, const char* step,
  const RepairReport::Step& figures, bool phase)
{
  const double mean = figures.Paths > 0 ? double(figures.PairsSwapped) / figures.Paths : 0.0;
  std::printf("| %s | %lld | %s | %zu | %s | %lld | %.2f | %lld | %.0f | %.3f |\n", mesh,
    static_cast<long long>(triangles), step, figures.Roots,
    phase ? (figures.Regrow ? "yes" : "no") : "", static_cast<long long>(figures.Paths),
    double(figures.QueueEntries) / triangles, static_cast<long long>(figures.LongestPath), mean,
    figures.Seconds);
}
} // namespace

int main(int argc, char* argv[])
{
  // --unguided: breadth-first bounded searches and phases, as without the geometry (for
  // comparison); --breadth-first-phases: the same for the phases only; --quad-dominant: the holes
  // of closed parts not gathered (Keep Triangles mode).
  bool unguided = false;
  bool breadthFirstPhases = false;
  bool gatherHoles = true;
  int first = 1;
  for (; first < argc && argv[first][0] == '-'; ++first)
  {
    const std::string option = argv[first];
    if (option != "--unguided" && option != "--breadth-first-phases" && option != "--quad-dominant")
    {
      std::fprintf(stderr, "tritoquad_repair: unknown option %s\n", option.c_str());
      return 1;
    }
    unguided = unguided || option == "--unguided";
    breadthFirstPhases = breadthFirstPhases || option == "--breadth-first-phases";
    gatherHoles = gatherHoles && option != "--quad-dominant";
  }
  if (first == argc)
  {
    std::fprintf(stderr,
      "usage: tritoquad_repair [--unguided] [--breadth-first-phases] [--quad-dominant] "
      "MESH.vtp ...\n");
    return 1;
  }
  std::printf("| mesh | triangles | step | roots | regrow | paths | queue entries per triangle | "
              "longest path (pairs) | mean path (pairs) | time (s) |\n");
  std::printf("|---|---:|---|---:|---|---:|---:|---:|---:|---:|\n");
  for (int a = first; a < argc; ++a)
  {
    // The mesh: a file, or one of the speed benchmark's grids.
    const std::string arg = argv[a];
    vtkSmartPointer<vtkPolyData> input;
    std::string name = arg;
    if (arg.rfind("grid:", 0) == 0 || arg.rfind("curved:", 0) == 0)
    {
      input = tqtest::JitteredGrid(std::atoll(arg.c_str() + arg.find(':') + 1), arg[0] == 'c');
    }
    else
    {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName(arg.c_str());
      reader->Update();
      input = reader->GetOutput();
      name = vtksys::SystemTools::GetFilenameWithoutLastExtension(arg);
    }
    // The triangles and the points as the core steps take them (a pure triangle mesh).
    const tqtest::CoreMesh core = tqtest::ToCore(input);
    TriangleMesh mesh = core.Mesh();
    const vtkIdType n = mesh.NumberOfTriangles;
    // The steps before the repair, as tqConvert.cxx runs them with the default options.
    LocalMesh local;
    if (CanRenumber(mesh) && n >= GetRenumberingThreshold() && !IsNumberedLocally(mesh))
    {
      RenumberForLocality(mesh, local);
      mesh = local.Mesh;
    }
    LargeVector<unsigned char> usable;
    MarkUsableTriangles(mesh.Points, mesh.Triangles, n, usable);
    MeshTopology topology;
    BuildMeshTopology(mesh.Triangles, n, topology, false);
    PairingOptions scoring;
    scoring.Usable = usable.data();
    LargeVector<float> quality;
    ScoreCandidatePairs(mesh.Points, mesh.Triangles, topology, scoring, quality);
    LargeVector<vtkIdType> front;
    PairByAdvancingFront(topology, quality, front);
    LargeVector<unsigned char> admissible;
    AdmissibleSides(topology, quality, admissible);

    RepairReport best;
    double bestSeconds = -1.0;
    vtkIdType left = 0;
    // As in a conversion, the repair's arrays reuse the mappings the runs before freed
    // (tqMemory.h's LargeBlockScope), not fresh pages each run.
    LargeBlockScope reuse;
    for (int run = 0; run < Runs; ++run)
    {
      LargeVector<vtkIdType> mate = front;
      RepairReport report;
      // (As in the default Conforming mode, unless --quad-dominant: the holes of closed parts
      // gathered after the last phase, in its time.)
      RepairGeometry geometry;
      geometry.Points = mesh.Points;
      geometry.Triangles = mesh.Triangles;
      geometry.NumberOfPoints = mesh.NumberOfPoints;
      geometry.GuidePhases = !breadthFirstPhases;
      RepairLeftovers(topology, admissible, mate, Options().RepairSearchLimit, true, nullptr,
        &report, gatherHoles, unguided ? RepairGeometry() : geometry);
      double seconds = report.Bounded.Seconds;
      for (const RepairReport::Step& phase : report.Phases)
      {
        seconds += phase.Seconds;
      }
      if (bestSeconds < 0.0 || seconds < bestSeconds)
      {
        best = report;
        bestSeconds = seconds;
        left = CountUnpaired(mate);
      }
    }
    std::printf("| %s | %lld | front (leaves %lld unpaired) | | | | | | | |\n", name.c_str(),
      static_cast<long long>(n), static_cast<long long>(CountUnpaired(front)));
    const std::string bounded = best.Unpairable > 0
      ? "bounded searches (" + std::to_string(best.Unpairable) + " proven unpairable)"
      : std::string("bounded searches");
    PrintStep(name.c_str(), n, bounded.c_str(), best.Bounded, false);
    for (size_t k = 0; k < best.Phases.size(); ++k)
    {
      const std::string step = best.Phases[k].Gathering
        ? std::string("gathering the holes")
        : "phase " + std::to_string(k + 1) + (best.Guided ? " (guided)" : "");
      PrintStep(name.c_str(), n, step.c_str(), best.Phases[k], true);
    }
    size_t entries = best.Bounded.QueueEntries;
    for (const RepairReport::Step& phase : best.Phases)
    {
      entries += phase.QueueEntries;
    }
    std::printf("| %s | %lld | repair (leaves %lld unpaired) | | | | %.2f | | | %.3f |\n",
      name.c_str(), static_cast<long long>(n), static_cast<long long>(left), double(entries) / n,
      bestSeconds);
  }
  return 0;
}
