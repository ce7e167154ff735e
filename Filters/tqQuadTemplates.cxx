#include "tqQuadTemplates.h"

namespace tritoquad
{

//------------------------------------------------------------------------------
std::vector<LocalQuad> QuadTemplate(int mask)
{
  for (int r = 0; r < 4; ++r)
  {
    const int a = r, b = (r + 1) % 4, c = (r + 2) % 4, d = (r + 3) % 4;
    if (mask == ((1 << a) | (1 << c)) && r < 2)
    {
      // Two opposite sides: cut across.
      return { { a, 4 + a, 4 + c, d }, { 4 + a, b, c, 4 + c } };
    }
    if (mask == ((1 << a) | (1 << b)))
    {
      // Two adjacent sides around corner b: three quads about the interior point.
      constexpr int I = InteriorCorner;
      return { { 4 + a, b, 4 + b, I }, { a, 4 + a, I, d }, { I, 4 + b, c, d } };
    }
  }
  // All four sides: four quads about the interior point.
  constexpr int I = InteriorCorner;
  return { { 0, 4, I, 7 }, { 1, 5, I, 4 }, { 2, 6, I, 5 }, { 3, 7, I, 6 } };
}

//------------------------------------------------------------------------------
std::vector<LocalQuad> FoldFollowingTemplate(int mask)
{
  constexpr int J0 = DiagonalCorner0, J2 = DiagonalCorner2;
  if (mask == 5)
  {
    // Sides 0 and 2 split (midpoints 4 and 6).
    return { { 0, 4, J0, 3 }, { 4, 1, J2, J0 }, { 1, 2, 6, J2 }, { J0, J2, 6, 3 } };
  }
  // Sides 1 and 3 split (midpoints 5 and 7).
  return { { 0, 1, J0, 7 }, { 1, 5, J2, J0 }, { 5, 2, 3, J2 }, { J0, J2, 3, 7 } };
}

} // namespace tritoquad
