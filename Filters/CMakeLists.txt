# The VTK class is the public face; the algorithm lives in plain C++ (namespace tritoquad) in the
# tq*.h/.cxx files, one step of the method each, so that tests can drive it directly.
set(classes
  vtkTriangleToQuadFilter)

set(sources
  tqMeshTopology.cxx
  tqPairing.cxx
  tqAllQuad.cxx)

set(private_headers
  tqMeshTopology.h
  tqPairing.h
  tqAllQuad.h)

vtk_module_add_module(TriToQuad::Filters
  CLASSES         ${classes}
  SOURCES         ${sources}
  PRIVATE_HEADERS ${private_headers})

# LEMON (Debian liblemon-dev, Boost licence) for the Optimal strategy; its maximum-weight
# matching is header-only templates.
find_path(TRITOQUAD_LEMON_INCLUDE_DIR lemon/matching.h)
if (TRITOQUAD_LEMON_INCLUDE_DIR)
  vtk_module_include(TriToQuad::Filters PRIVATE "${TRITOQUAD_LEMON_INCLUDE_DIR}")
  vtk_module_definitions(TriToQuad::Filters PRIVATE TRITOQUAD_HAVE_LEMON)
  message(STATUS "TriToQuad: Optimal pairing with LEMON from ${TRITOQUAD_LEMON_INCLUDE_DIR}")
else ()
  message(WARNING "TriToQuad: LEMON not found (liblemon-dev): the Optimal strategy is disabled")
endif ()
