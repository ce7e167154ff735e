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
