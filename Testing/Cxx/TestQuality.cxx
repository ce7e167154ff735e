// The optional quality arrays agree with vtkMeshQuality run on the same output.
#include "TestHelpers.h"
#include "tqCandidatePairs.h" // ScoringLanes
#include "tqQualityArrays.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkPoints.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace tqtest;

TEST(Quality, ArraysAgreeWithVtkMeshQuality)
{
  for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::KEEP_TRIANGLES })
  {
    vtkSmartPointer<vtkPolyData> out = Convert(ReadData("hemisphere_scattered.vtp"),
      [&](vtkTriangleToQuadFilter* f)
      {
        f->SetAllQuadMode(mode);
        f->ComputeQualityOn();
      });
    using Type = vtkMeshQuality::QualityMeasureTypes;
    struct Measure
    {
      const char* Array;
      Type Kind;
    };
    const Measure measures[] = { { "ScaledJacobian", Type::SCALED_JACOBIAN },
      { "AspectRatio", Type::ASPECT_RATIO }, { "MinimumAngle", Type::MIN_ANGLE },
      { "MaximumAngle", Type::MAX_ANGLE } };
    for (const Measure& m : measures)
    {
      vtkNew<vtkMeshQuality> reference;
      reference->SetInputData(out);
      reference->SetTriangleQualityMeasure(m.Kind);
      reference->SetQuadQualityMeasure(m.Kind);
      reference->Update();
      vtkDataArray* expected = reference->GetOutput()->GetCellData()->GetArray("Quality");
      vtkDataArray* actual = out->GetCellData()->GetArray(m.Array);
      ASSERT_NE(actual, nullptr) << m.Array;
      for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
      {
        ASSERT_NEAR(actual->GetTuple1(c), expected->GetTuple1(c), 1e-12)
          << m.Array << " cell " << c;
      }
    }
    // QuadQuality: the pairing's eta on quads, NaN elsewhere; the summary matches the arrays.
    vtkDataArray* eta = out->GetCellData()->GetArray("QuadQuality");
    vtkDataArray* jacobian = out->GetCellData()->GetArray("ScaledJacobian");
    vtkDataArray* minAngle = out->GetCellData()->GetArray("MinimumAngle");
    vtkDataArray* maxAngle = out->GetCellData()->GetArray("MaximumAngle");
    double etaMin = 1.0, etaSum = 0.0;
    vtkIdType quads = 0, acceptable = 0;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      const bool quad = out->GetCellType(c) == VTK_QUAD;
      EXPECT_EQ(std::isnan(eta->GetTuple1(c)), !quad);
      if (quad)
      {
        EXPECT_GE(eta->GetTuple1(c), 0.0);
        EXPECT_LE(eta->GetTuple1(c), 1.0);
        // eta = 1 - max deviation from 90 degrees / 90, so it bounds both extreme angles.
        const double deviation = 90.0 * (1.0 - eta->GetTuple1(c));
        EXPECT_LE(maxAngle->GetTuple1(c), 90.0 + deviation + 1e-6);
        EXPECT_GE(minAngle->GetTuple1(c), 90.0 - deviation - 1e-6);
        etaMin = std::min(etaMin, eta->GetTuple1(c));
        etaSum += eta->GetTuple1(c);
        ++quads;
        acceptable += jacobian->GetTuple1(c) >= 0.3 && minAngle->GetTuple1(c) >= 45.0 &&
          maxAngle->GetTuple1(c) <= 135.0;
      }
    }
    EXPECT_NEAR(out->GetFieldData()->GetArray("QuadQualityMinimum")->GetTuple1(0), etaMin, 1e-12);
    EXPECT_NEAR(
      out->GetFieldData()->GetArray("QuadQualityMean")->GetTuple1(0), etaSum / quads, 1e-12);
    EXPECT_EQ(FieldValue(out, "AcceptableQuads"), acceptable);
    EXPECT_GT(acceptable, quads / 4);
  }
  // Off by default: no arrays.
  vtkSmartPointer<vtkPolyData> plain = Convert(ReadData("torus.vtp"));
  EXPECT_EQ(plain->GetCellData()->GetArray("QuadQuality"), nullptr);
}

TEST(Quality, BatchedQuadMeasuresAreThoseOfEachQuad)
{
  // AddQualityArrays measures quads several at a time (2 with SSE2, 4 with AVX2, 8 with
  // AVX-512) and must give every quad QuadMeasures' values exactly, at every width this processor
  // has: the outputs of scattered, slivered and shuffled meshes in every mode, and a mesh of quads
  // that QuadMeasures treats apart (collapsed, a side of length 0, flat, with a non-finite corner,
  // reflex), each among ordinary quads, in every position of a batch.
  std::vector<vtkSmartPointer<vtkPolyData>> outputs;
  for (vtkSmartPointer<vtkPolyData> mesh : { ReadData("hemisphere_scattered.vtp"),
         SliveredCadPart(48), Shuffled(JitteredGrid(20000, true), 2) })
  {
    for (int mode : { vtkTriangleToQuadFilter::KEEP_TRIANGLES, vtkTriangleToQuadFilter::CONFORMING,
           vtkTriangleToQuadFilter::SUBDIVIDE_ALL })
    {
      outputs.push_back(
        Convert(mesh, [mode](vtkTriangleToQuadFilter* f) { f->SetAllQuadMode(mode); }));
    }
  }
  {
    const double special[][4][3] = {
      { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 1, 1, 0 } },                // collapsed
      { { 0, 0, 0 }, { 0, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } },                // a side of length 0
      { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 3, 0, 0 } },                // flat: no normal
      { { 0, 0, 0 }, { 1, 0, 0 }, { 1, NAN, 0 }, { 0, 1, 0 } },              // non-finite
      { { 0, 0, 0 }, { 2, 0, 0 }, { 0.5, 0.5, 0 }, { 0, 2, 0 } },            // reflex
      { { 0, 0, 0 }, { 1e-31, 0, 0 }, { 1e-31, 1e-31, 0 }, { 0, 1e-31, 0 } } // below Verdict's
    };
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cells;
    const double ordinary[4][3] = { { 0, 0, 0 }, { 1.1, 0.1, 0 }, { 1, 0.9, 0.2 }, { -0.1, 1, 0 } };
    for (int round = 0; round < 40; ++round)
    {
      const double(*quad)[3] = round % 3 == 0 ? special[(round / 3) % 6] : ordinary;
      vtkIdType ids[4];
      for (int k = 0; k < 4; ++k)
      {
        ids[k] = points->InsertNextPoint(quad[k][0] + round, quad[k][1], quad[k][2]);
      }
      cells->InsertNextCell(4, ids);
    }
    vtkNew<vtkPolyData> quads;
    quads->SetPoints(points);
    quads->SetPolys(cells);
    outputs.push_back(vtkSmartPointer<vtkPolyData>(quads.GetPointer()));
  }
  const char* names[5] = { "QuadQuality", "ScaledJacobian", "AspectRatio", "MinimumAngle",
    "MaximumAngle" };
  std::vector<int> widths;
  for (int maximum : { 1, 2, 4, 8 })
  {
    const int lanes = tritoquad::ScoringLanes(maximum);
    if (std::find(widths.begin(), widths.end(), lanes) == widths.end())
    {
      widths.push_back(lanes);
    }
  }
  ASSERT_EQ(widths.front(), 1);
  for (size_t w = 0; w < widths.size() * outputs.size(); ++w)
  {
    const int lanes = widths[w / outputs.size()];
    const size_t o = w % outputs.size();
    SCOPED_TRACE(lanes);
    vtkNew<vtkPolyData> out;
    out->ShallowCopy(outputs[o]); // (the arrays of each width on a copy of their own)
    out->GetCellData()->Initialize();
    tritoquad::AddQualityArrays(out, lanes);
    vtkIdType measured = 0;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      vtkIdType count;
      const vtkIdType* ids;
      out->GetCellPoints(c, count, ids);
      if (count != 4)
      {
        continue;
      }
      double p[4][3], expected[5];
      for (int k = 0; k < 4; ++k)
      {
        out->GetPoint(ids[k], p[k]);
      }
      tritoquad::QuadMeasures(p, expected);
      for (int m = 0; m < 5; ++m)
      {
        const double actual = out->GetCellData()->GetArray(names[m])->GetTuple1(c);
        ASSERT_EQ(std::memcmp(&actual, &expected[m], sizeof(double)), 0)
          << "output " << o << ", cell " << c << ", " << names[m] << ": " << actual << " against "
          << expected[m];
      }
      ++measured;
    }
    EXPECT_GT(measured, 0) << "output " << o;
  }
}
