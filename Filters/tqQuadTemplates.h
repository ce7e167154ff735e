/**
 * @file tqQuadTemplates.h
 * @brief Step 5 (stage 2): how a quad with split sides is cut into quads.
 *
 * A quad can be cut into quads without a new hanging node exactly when an even number of its
 * sides are split: two opposite sides, 2 quads; two adjacent sides, 3 quads about an interior
 * point; all four, 4 quads about an interior point. A template lists the pieces in local point
 * numbers: corners 0-3, side midpoints 4-7 (side i runs from corner i to corner i+1), and 8 the
 * interior point (placed by tqPointPlacement.h).
 */
#ifndef tqQuadTemplates_h
#define tqQuadTemplates_h

#include "TriToQuadFiltersModule.h" // for the export macro

#include <array>  // for LocalQuad
#include <vector> // for the list of pieces

namespace tritoquad
{

using LocalQuad = std::array<int, 4>;
/// The local number of a template's interior point.
constexpr int InteriorCorner = 8;
/// The local numbers of the fold-following template's two points on the diagonal 0-2, the
/// first nearer corner 0.
constexpr int DiagonalCorner0 = 8;
constexpr int DiagonalCorner2 = 9;

/// An odd number of split sides (bits of mask): no template, the quad keeps a hanging node.
inline bool HasOddSplitSides(int mask)
{
  return ((mask & 1) ^ ((mask >> 1) & 1) ^ ((mask >> 2) & 1) ^ ((mask >> 3) & 1)) != 0;
}

/// The pieces of a quad whose split sides are mask (non-zero, even).
TRITOQUADFILTERS_EXPORT std::vector<LocalQuad> QuadTemplate(int mask);

/**
 * For two opposite split sides (mask 5 or 10), the 4 pieces that follow the pair's fold: two
 * points on the removed diagonal 0-2 (DiagonalCorner0, DiagonalCorner2), so that each piece lies
 * in one of the pair's triangles or is cut by the diagonal itself and so is folded no more than
 * the pair. Used where the plain cut across (2 pieces, each straddling the fold) would give an
 * invalid piece (tqAllQuad.h).
 */
TRITOQUADFILTERS_EXPORT std::vector<LocalQuad> FoldFollowingTemplate(int mask);

/// The number of quads QuadTemplate(mask) gives (1 for mask 0: the quad whole).
inline int NumberOfPieces(int mask)
{
  return mask == 0 ? 1 : (mask == 15 ? 4 : (mask == 5 || mask == 10 ? 2 : 3));
}

} // namespace tritoquad

#endif
