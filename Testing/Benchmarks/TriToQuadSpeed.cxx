// Speed and memory of vtkTriangleToQuadFilter against vtkPolyDataNormals on the same meshes.
//
//   tritoquad_speed [--all-points] [--flip-walks] [--cold] [max triangles, default 4000000]
//                   [min triangles, default 0] [backend ...]
//   tritoquad_speed [--all-points] [--flip-walks] [--cold] --files BACKEND MESH.vtp ...
//
// (--all-points: a row per mesh conforming with Smoothing All Points, the quality mode; best of
// 2 runs instead of 7, since it takes tens of seconds at 4 million triangles; --flip-walks: a
// row per mesh in Flip Walks mode, default smoothing; --cold: each run after a pause of a few
// seconds instead of in warm memory, see PrepareMemory)
// (backends default to Sequential and STDThread; --files: the given meshes instead of the
// generated ones, for instance those of make_user_meshes.py)
// Generates planar and curved triangle meshes (a jittered grid, each cell split along its
// shorter diagonal: a Delaunay-like mesh; curved: the same lifted onto a smooth bump) of 10
// thousand to 4 million triangles and prints, for the Sequential and the STDThread SMP backends:
// the time of each stage of the filter, its total, the peak memory above what the process held
// before the call (VmHWM after resetting it through /proc/self/clear_refs, less the code and file
// pages the call read in: RssFile's growth), and in the same run the
// time of vtkPolyDataNormals (defaults, splitting off) with the ratio of the two. Not a test: it
// only prints figures.
#include "TestHelpers.h" // the generated meshes
#include "tqMemory.h"    // AllocateLarge, PrepareForWriting: the warm memory before each run
#include "vtkTriangleToQuadFilter.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkXMLPolyDataReader.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <malloc.h> // malloc_trim: return freed heap pages before measuring
#include <new>      // std::bad_alloc
#include <numeric>
#include <string>
#include <thread> // std::this_thread::sleep_for: --cold
#include <vector>

namespace
{
// Each figure is the best of this many runs: on the 2-core VM the figures were measured on, one
// run of the same conversion takes up to 15% longer than another.
constexpr int Repeats = 7;

// The state of the system's free memory each timed run starts in. This virtual machine hands the
// memory freed to the system back to the hypervisor a moment later (free page reporting), and a
// run then writes such pages at about 1 ms per MB where recently freed ones cost 0.05 ms per MB (a
// small program: 500 MB in huge pages, 0.55-0.78 s after a 3 s pause, 0.022 s at once): how much
// of a conversion's fresh memory is warm depended on when the system last handed memory back, and
// a row could run slow in all its 7 runs (Gmsh's 4-million-triangle torus, conforming: 0.95-0.98
// s, or 1.15-1.18 s with its repair and stage 2 slow, 1.33-1.57 s after a pause of 3 s). Right
// before each run, ours and vtkPolyDataNormals' alike, the benchmark writes and frees WarmBytes
// per triangle in huge pages, more than either maps (a 4-million-triangle conversion maps about
// 190 bytes per triangle afresh), so that every run finds warm memory, as on a machine without
// page reporting (the 4-million-triangle torus: 0.945-0.965 s in every one of 17 runs, the first
// of each process included). With --cold, each run follows a pause instead, so that its memory
// is what a single conversion (one Apply) after the application has been idle finds here.
constexpr std::size_t WarmBytes = 256;
constexpr int ColdPauseSeconds = 4;
bool ColdRuns = false;

void PrepareMemory(vtkIdType triangles)
{
  if (ColdRuns)
  {
    std::this_thread::sleep_for(std::chrono::seconds(ColdPauseSeconds));
    return;
  }
  // (Outside a LargeBlockScope AllocateLarge maps afresh, in huge pages, and FreeLarge unmaps.)
  const std::size_t bytes = std::max<std::size_t>(std::size_t(64) << 20, WarmBytes * triangles);
  try
  {
    void* warm = tritoquad::AllocateLarge(bytes);
    tritoquad::PrepareForWriting(warm, bytes);
    tritoquad::FreeLarge(warm);
  }
  catch (const std::bad_alloc&)
  {
    // No warm memory to be had: the run starts as it is.
  }
}

long StatusKB(const char* key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind(key, 0) == 0)
    {
      return std::atol(line.c_str() + std::string(key).size() + 1);
    }
  }
  return -1;
}

struct Measure
{
  double Seconds = 0.0;
  double PeakMB = 0.0;
  std::vector<double> Stages;
  vtkIdType Quads = 0;
};

// One run of the filter: its time, stage times and output size, and the peak memory above what the
// process held before the call.
Measure RunFilter(vtkPolyData* mesh, int mode, int smoothing, bool quality)
{
  Measure m;
  PrepareMemory(mesh->GetNumberOfCells());
  malloc_trim(0); // so that the peak counts pages this call touches, not reused free ones
  std::ofstream("/proc/self/clear_refs") << "5"; // reset VmHWM to the current RSS
  const long before = StatusKB("VmRSS:");
  const long fileBefore = StatusKB("RssFile:");
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputData(mesh);
  filter->SetAllQuadMode(mode);
  filter->SetSmoothing(smoothing);
  filter->SetComputeQuality(quality);
  const double start = vtkTimerLog::GetUniversalTime();
  filter->Update();
  m.Seconds = vtkTimerLog::GetUniversalTime() - start;
  const long peak = StatusKB("VmHWM:");
  // Not counted: the pages of the libraries' code and other files the call maps in, which a
  // process reads in once, the first time a step runs (RssFile grows by about 0.9 MiB in the
  // first conversion of a process, by nothing in the next ones), not per triangle.
  const long filePages = std::max(0L, StatusKB("RssFile:") - fileBefore);
  m.PeakMB = (peak - before - filePages) / 1024.0;
  vtkDataArray* stages = filter->GetOutput()->GetFieldData()->GetArray("TriToQuadStageSeconds");
  m.Stages.assign(stages->GetNumberOfComponents(), 0.0);
  for (int k = 0; k < stages->GetNumberOfComponents(); ++k)
  {
    m.Stages[k] = stages->GetComponent(0, k);
  }
  m.Quads = filter->GetOutput()->GetNumberOfCells();
  return m;
}

// One run of vtkPolyDataNormals (defaults, splitting off): its time.
double RunNormals(vtkPolyData* mesh)
{
  PrepareMemory(mesh->GetNumberOfCells());
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->SplittingOff();
  const double start = vtkTimerLog::GetUniversalTime();
  normals->Update();
  return vtkTimerLog::GetUniversalTime() - start;
}

// With --all-points, a row conforming with Smoothing All Points too; with --flip-walks, a row in
// Flip Walks mode.
bool AllPointsRows = false;
bool FlipWalksRows = false;

// The rows of one mesh: quad-dominant and conforming (default smoothing: New Points), and
// vtkPolyDataNormals.
void PrintRows(const char* backend, const std::string& name, vtkPolyData* mesh)
{
  const vtkIdType n = mesh->GetNumberOfCells();
  struct Row
  {
    int Mode, Smoothing;
    bool Quality;
    int Repeats;
    const char* Label;
  };
  std::vector<Row> rows = { { vtkTriangleToQuadFilter::KEEP_TRIANGLES,
                              vtkTriangleToQuadFilter::NEW_POINTS, false, Repeats,
                              "quad-dominant" },
    { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::NEW_POINTS, false, Repeats,
      "conforming" },
    { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::NEW_POINTS, true, Repeats,
      "conforming, ComputeQuality" } };
  if (AllPointsRows)
  {
    rows.push_back({ vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::ALL_POINTS,
      false, 2, "conforming, All Points" });
  }
  if (FlipWalksRows)
  {
    rows.push_back({ vtkTriangleToQuadFilter::FLIP_WALKS, vtkTriangleToQuadFilter::NEW_POINTS,
      false, Repeats, "flip walks" });
  }
  // Round by round, vtkPolyDataNormals and then one run of each row, so that both sides of a
  // ratio are measured in the same periods of the machine (on the 2-core VM a slow period can
  // last longer than the 7 runs of one row: measured one side after the other, the ratio of the
  // planar grid's quad-dominant row read 0.35 in one run of the benchmark, 0.24 in the next).
  // Time: the best run of each; memory: the worst (the heap's layout varies from run to run).
  // The rows run in another order in each round (the permutations in turn), so that every row
  // runs after every other one, and not always right after vtkPolyDataNormals: at 4 million
  // triangles that takes 4 to 10 s here, long enough for the system to hand the memory a
  // conversion freed back to the hypervisor, and a conversion then writes fresh memory wherever
  // it needs more than the one before it freed (in the fixed order, the grids' quad-dominant
  // 4-million-triangle row, first after normals, took 0.94-0.95 s against 0.64-0.67 s in turned
  // orders, and the conforming row, after the smaller quad-dominant one, 0.98-0.99 s against
  // 0.86 s for the same conversion after the conforming one).
  std::vector<Measure> best(rows.size());
  std::vector<bool> measured(rows.size(), false);
  std::vector<size_t> order(rows.size());
  std::iota(order.begin(), order.end(), size_t(0));
  double normals = 0.0;
  for (int round = 0; round < Repeats; ++round, std::next_permutation(order.begin(), order.end()))
  {
    const double seconds = RunNormals(mesh);
    normals = round == 0 ? seconds : std::min(normals, seconds);
    for (const size_t i : order)
    {
      if (round >= rows[i].Repeats)
      {
        continue;
      }
      const Measure m = RunFilter(mesh, rows[i].Mode, rows[i].Smoothing, rows[i].Quality);
      const double peak = std::max(best[i].PeakMB, m.PeakMB);
      if (!measured[i] || m.Seconds < best[i].Seconds)
      {
        best[i] = m;
        measured[i] = true;
      }
      best[i].PeakMB = peak;
    }
  }
  for (size_t i = 0; i < rows.size(); ++i)
  {
    const Measure& m = best[i];
    std::printf(
      "| %s | %s | %lld | %s |", backend, name.c_str(), static_cast<long long>(n), rows[i].Label);
    for (size_t k = 0; k < 11; ++k)
    {
      std::printf(" %.3f |", k < m.Stages.size() ? m.Stages[k] : 0.0);
    }
    std::printf(" %.3f | %.1f | %.0f | %.3f | %.2f |\n", m.Seconds, m.PeakMB,
      m.PeakMB * 1024.0 * 1024.0 / n, normals, m.Seconds / normals);
    std::fflush(stdout);
  }
}

void PrintHeader()
{
  std::printf("| backend | mesh | triangles | mode | input | topology | candidates | pairing | "
              "repair | stage 2 | smoothing | locality | points | cells | summary | total (s) | "
              "peak MB | bytes/triangle | "
              "normals (s) | ratio |\n");
  std::printf("|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|-"
              "--:|---:|---:|\n");
}
} // namespace

int main(int argc, char* argv[])
{
  const char* usage =
    "usage: tritoquad_speed [--all-points] [--flip-walks] [--cold] [max triangles, default "
    "4000000]\n"
    "                       [min triangles, default 0] [backend ...]\n"
    "       tritoquad_speed [--all-points] [--flip-walks] [--cold] --files BACKEND MESH.vtp ...\n";
  for (; argc > 1 && std::string(argv[1]).rfind("--", 0) == 0 && std::string(argv[1]) != "--files";
       --argc, ++argv)
  {
    const std::string option = argv[1];
    AllPointsRows = AllPointsRows || option == "--all-points";
    FlipWalksRows = FlipWalksRows || option == "--flip-walks";
    ColdRuns = ColdRuns || option == "--cold";
    if (option != "--all-points" && option != "--flip-walks" && option != "--cold")
    {
      // (An unknown option, --help among them, would otherwise run the whole benchmark.)
      std::fputs(usage, option == "--help" ? stdout : stderr);
      return option == "--help" ? 0 : 2;
    }
  }
  if (argc > 2 && std::string(argv[1]) == "--files")
  {
    const char* backend = argv[2];
    if (!vtkSMPTools::SetBackend(backend))
    {
      std::fprintf(stderr, "Unknown SMP backend %s\n", backend);
      return 1;
    }
    PrintHeader();
    for (int i = 3; i < argc; ++i)
    {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName(argv[i]);
      reader->Update();
      std::string name = vtksys::SystemTools::GetFilenameWithoutLastExtension(argv[i]);
      PrintRows(backend, name, reader->GetOutput());
    }
    return 0;
  }
  const vtkIdType maximum = argc > 1 ? std::atoll(argv[1]) : 4000000;
  const vtkIdType minimum = argc > 2 ? std::atoll(argv[2]) : 0;
  std::vector<std::string> backends;
  for (int i = 3; i < argc; ++i)
  {
    backends.emplace_back(argv[i]);
  }
  if (backends.empty())
  {
    backends = { "Sequential", "STDThread" };
  }
  PrintHeader();
  for (const std::string& name : backends)
  {
    const char* backend = name.c_str();
    if (!vtkSMPTools::SetBackend(backend))
    {
      std::fprintf(stderr, "Unknown SMP backend %s\n", backend);
      return 1;
    }
    for (vtkIdType size : { 10000, 100000, 1000000, 4000000 })
    {
      if (size > maximum || size < minimum)
      {
        continue;
      }
      for (bool curved : { false, true })
      {
        vtkSmartPointer<vtkPolyData> mesh = tqtest::JitteredGrid(size, curved);
        PrintRows(backend, curved ? "curved" : "planar", mesh);
      }
    }
  }
  return 0;
}
