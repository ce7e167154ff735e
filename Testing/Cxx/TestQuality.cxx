// The optional quality arrays agree with vtkMeshQuality run on the same output.
#include "TestHelpers.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"

#include <gtest/gtest.h>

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
