// tritoquad: convert a triangle mesh file to quads with vtkTriangleToQuadFilter.
//
//   tritoquad [options] [input [output]]
//
// With no input, converts the bundled sample Data/hemisphere_scattered.vtp and writes
// hemisphere_scattered_quads.vtp in the current directory. Options are named as the ParaView
// properties (see --help).
#include "vtkTriangleToQuadFilter.h"

#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkFieldData.h"
#include "vtkGenericDataObjectReader.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPLYWriter.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLReader.h"
#include "vtkSTLWriter.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLGenericDataObjectReader.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

namespace
{
std::string Normalised(std::string s)
{
  std::string out;
  for (char c : s)
  {
    if (std::isalnum(static_cast<unsigned char>(c)))
    {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return out;
}

void Usage()
{
  std::cout
    << "usage: tritoquad [options] [input [output]]\n"
       "Converts a triangle mesh (.vtp .vtu .vtk .stl .obj .ply) to quads and writes the result\n"
       "(format by the output's extension: .vtp .vtk .stl .ply). Without an input it converts the\n"
       "bundled sample hemisphere_scattered.vtp.\n"
       "options (named as the ParaView properties):\n"
       "  --PairingStrategy  'Advancing Front' (default) | Greedy | Optimal\n"
       "  --FeatureAngle     degrees, default 30\n"
       "  --MinimumQuality   0..1, default 0\n"
       "  --RegionArray      cell array name; never join across different values\n"
       "  --RepairLeftovers  1 (default) | 0\n"
       "  --AllQuadMode      Conforming (default) | 'Keep Triangles' | 'Hanging Nodes' |\n"
       "                     'Subdivide All' | 'Flip Walks'\n"
       "  --InteriorPoint    Incenter (default) | Centroid\n"
       "  --Smoothing        Off | 'New Points' (default) | 'All Points'\n"
       "  --SmoothingIterations  passes of the quality stage, default 5\n"
       "  --quiet            no progress output\n";
}

vtkSmartPointer<vtkPolyData> ReadMesh(const std::string& path)
{
  const std::string ext =
    vtksys::SystemTools::LowerCase(vtksys::SystemTools::GetFilenameLastExtension(path));
  vtkSmartPointer<vtkDataObject> data;
  if (ext == ".stl")
  {
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutputDataObject(0);
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutputDataObject(0);
  }
  else if (ext == ".ply")
  {
    vtkNew<vtkPLYReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutputDataObject(0);
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkGenericDataObjectReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutput();
  }
  else
  {
    vtkNew<vtkXMLGenericDataObjectReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutput();
  }
  if (auto* poly = vtkPolyData::SafeDownCast(data))
  {
    return poly;
  }
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    // Surface cells of an unstructured grid (as Gmsh or Exodus readers give) become polydata.
    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(grid);
    surface->PassThroughCellIdsOff();
    surface->Update();
    return surface->GetOutput();
  }
  return nullptr;
}

bool WriteMesh(vtkPolyData* mesh, const std::string& path)
{
  const std::string ext =
    vtksys::SystemTools::LowerCase(vtksys::SystemTools::GetFilenameLastExtension(path));
  if (ext == ".stl")
  {
    vtkNew<vtkSTLWriter> writer; // STL holds triangles only: VTK triangulates the quads
    writer->SetInputData(mesh);
    writer->SetFileName(path.c_str());
    return writer->Write() == 1;
  }
  if (ext == ".ply")
  {
    vtkNew<vtkPLYWriter> writer;
    writer->SetInputData(mesh);
    writer->SetFileName(path.c_str());
    return writer->Write() == 1;
  }
  if (ext == ".vtk")
  {
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetInputData(mesh);
    writer->SetFileName(path.c_str());
    return writer->Write() == 1;
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(mesh);
  writer->SetFileName(path.c_str());
  // Inline binary XML, as the samples are written.
  writer->SetDataModeToBinary();
  return writer->Write() == 1;
}

vtkIdType FieldValue(vtkPolyData* mesh, const char* name)
{
  vtkDataArray* a = mesh->GetFieldData()->GetArray(name);
  return a ? static_cast<vtkIdType>(a->GetTuple1(0)) : -1;
}
} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkTriangleToQuadFilter> filter;
  std::string input, output;
  bool quiet = false;
  const std::map<std::string, int> strategies = {
    { "advancingfront", vtkTriangleToQuadFilter::ADVANCING_FRONT },
    { "greedy", vtkTriangleToQuadFilter::GREEDY }, { "optimal", vtkTriangleToQuadFilter::OPTIMAL }
  };
  const std::map<std::string, int> modes = { { "keeptriangles",
                                               vtkTriangleToQuadFilter::KEEP_TRIANGLES },
    { "conforming", vtkTriangleToQuadFilter::CONFORMING },
    { "hangingnodes", vtkTriangleToQuadFilter::HANGING_NODES },
    { "subdivideall", vtkTriangleToQuadFilter::SUBDIVIDE_ALL },
    { "flipwalks", vtkTriangleToQuadFilter::FLIP_WALKS } };
  const std::map<std::string, int> interiors = { { "incenter", vtkTriangleToQuadFilter::INCENTER },
    { "centroid", vtkTriangleToQuadFilter::CENTROID } };
  const std::map<std::string, int> smoothings = { { "off", vtkTriangleToQuadFilter::SMOOTHING_OFF },
    { "newpoints", vtkTriangleToQuadFilter::NEW_POINTS },
    { "allpoints", vtkTriangleToQuadFilter::ALL_POINTS } };

  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        std::cerr << "tritoquad: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    auto choose = [&](const std::map<std::string, int>& choices)
    {
      const std::string v = value();
      auto it = choices.find(Normalised(v));
      if (it == choices.end())
      {
        std::cerr << "tritoquad: " << arg << ": unknown value '" << v << "'\n";
        std::exit(2);
      }
      return it->second;
    };
    if (arg == "-h" || arg == "--help")
    {
      Usage();
      return 0;
    }
    else if (arg == "--PairingStrategy")
    {
      filter->SetPairingStrategy(choose(strategies));
    }
    else if (arg == "--FeatureAngle")
    {
      filter->SetFeatureAngle(std::atof(value().c_str()));
    }
    else if (arg == "--MinimumQuality")
    {
      filter->SetMinimumQuality(std::atof(value().c_str()));
    }
    else if (arg == "--RegionArray")
    {
      filter->SetRegionArrayName(value().c_str());
    }
    else if (arg == "--RepairLeftovers")
    {
      filter->SetRepairLeftovers(std::atoi(value().c_str()) != 0);
    }
    else if (arg == "--AllQuadMode")
    {
      filter->SetAllQuadMode(choose(modes));
    }
    else if (arg == "--InteriorPoint")
    {
      filter->SetInteriorPoint(choose(interiors));
    }
    else if (arg == "--Smoothing")
    {
      filter->SetSmoothing(choose(smoothings));
    }
    else if (arg == "--SmoothingIterations")
    {
      filter->SetSmoothingIterations(std::atoi(value().c_str()));
    }
    else if (arg == "--quiet")
    {
      quiet = true;
    }
    else if (!arg.empty() && arg[0] == '-')
    {
      std::cerr << "tritoquad: unknown option " << arg << "\n";
      Usage();
      return 2;
    }
    else if (input.empty())
    {
      input = arg;
    }
    else if (output.empty())
    {
      output = arg;
    }
    else
    {
      Usage();
      return 2;
    }
  }

  if (input.empty())
  {
    input = std::string(TRITOQUAD_SOURCE_DATA) + "/hemisphere_scattered.vtp";
    if (!vtksys::SystemTools::FileExists(input))
    {
      input = std::string(TRITOQUAD_INSTALLED_DATA) + "/hemisphere_scattered.vtp";
    }
  }
  if (output.empty())
  {
    output = vtksys::SystemTools::GetFilenameWithoutLastExtension(input) + "_quads.vtp";
  }

  vtkSmartPointer<vtkPolyData> mesh = ReadMesh(input);
  if (!mesh || mesh->GetNumberOfCells() == 0)
  {
    std::cerr << "tritoquad: could not read a surface mesh from " << input << "\n";
    return 1;
  }

  if (!quiet)
  {
    vtkNew<vtkCallbackCommand> progress;
    progress->SetCallback(
      [](vtkObject* caller, unsigned long, void*, void*)
      {
        auto* algorithm = static_cast<vtkAlgorithm*>(caller);
        std::cerr << "\rconverting: " << static_cast<int>(100 * algorithm->GetProgress()) << "%"
                  << std::flush;
      });
    filter->AddObserver(vtkCommand::ProgressEvent, progress);
  }
  filter->SetInputData(mesh);
  filter->ComputeQualityOn();
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  filter->Update();
  timer->StopTimer();
  if (!quiet)
  {
    std::cerr << "\n";
  }
  vtkPolyData* result = filter->GetOutput();
  if (!WriteMesh(result, output))
  {
    std::cerr << "tritoquad: could not write " << output << "\n";
    return 1;
  }

  // Summary: cells by type, and the quality figures the filter computed.
  vtkIdType quads = 0, triangles = 0, others = 0;
  for (vtkIdType i = 0; i < result->GetNumberOfCells(); ++i)
  {
    const int type = result->GetCellType(i);
    quads += type == VTK_QUAD ? 1 : 0;
    triangles += type == VTK_TRIANGLE ? 1 : 0;
    others += (type != VTK_QUAD && type != VTK_TRIANGLE) ? 1 : 0;
  }
  auto fieldDouble = [&](const char* name)
  {
    vtkDataArray* a = result->GetFieldData()->GetArray(name);
    return a ? a->GetTuple1(0) : 0.0;
  };
  const vtkIdType inputTriangles = FieldValue(result, "InputTriangles");
  const vtkIdType acceptable = FieldValue(result, "AcceptableQuads");
  std::cout << "input:  " << input << "\n"
            << "output: " << output << "\n"
            << "input triangles:       " << inputTriangles << "\n"
            << "output quads:          " << quads << "\n"
            << "output triangles:      " << triangles << "\n"
            << "other cells:           " << others << "\n"
            << "quads per triangle:    "
            << (inputTriangles > 0 ? static_cast<double>(quads) / inputTriangles : 0.0) << "\n"
            << "flip walks:            " << FieldValue(result, "FlipWalks") << " ("
            << FieldValue(result, "WalkedQuads") << " walked quads)\n"
            << "divided triangles:     " << FieldValue(result, "DividedTriangles") << "\n"
            << "split quads:           " << FieldValue(result, "SplitQuads") << "\n"
            << "added points:          " << FieldValue(result, "AddedPoints") << "\n"
            << "hanging nodes:         " << FieldValue(result, "HangingNodes") << "\n"
            << "quad quality (eta):    min " << fieldDouble("QuadQualityMinimum") << ", mean "
            << fieldDouble("QuadQualityMean") << "\n"
            << "scaled Jacobian:       min " << fieldDouble("ScaledJacobianMinimum") << "\n"
            << "acceptable quads:      " << acceptable << " ("
            << (quads ? 100.0 * acceptable / quads : 0.0)
            << "%: scaled Jacobian >= 0.3, angles in 45..135)\n"
            << "time:                  " << timer->GetElapsedTime() << " s\n";
  // The quality stage's own report (its eta: invalid quads count 0).
  if (vtkDataArray* smoothing = result->GetFieldData()->GetArray("SmoothingQuadQuality"))
  {
    std::cout << "smoothing (eta of the quads around movable points): before min "
              << smoothing->GetComponent(0, 1) << ", mean " << smoothing->GetComponent(0, 0)
              << "; after min " << smoothing->GetComponent(0, 3) << ", mean "
              << smoothing->GetComponent(0, 2) << "; " << FieldValue(result, "SmoothingMovedPoints")
              << " points moved in " << FieldValue(result, "SmoothingPasses") << " passes and "
              << FieldValue(result, "SmoothingGroupSteps") << " group steps; invalid quads "
              << FieldValue(result, "InvalidQuadsBefore") << " -> "
              << FieldValue(result, "InvalidQuadsAfter") << "\n";
  }
  return 0;
}
