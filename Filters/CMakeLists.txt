# The VTK class is the public face; the method lives in plain C++ (namespace tritoquad) in the
# tq*.h/.cxx files, one step a file, so that tests can drive it directly:
#   tqConvert           the driver: the steps in order, the pairing policy
#   tqLocality          around the steps: the mesh renumbered for locality, the result back
#   tqOptions           the options and the enumerations
#   tqMemory, tqMonitor large arrays; progress and abort
#   tqGeometry          normals, the quad quality eta, usable triangles, new points
#   tqMeshTopology      step 1: the edge topology
#   tqCandidatePairs    step 2: admissible pairs and their quality
#   tqPairGraph         the pairing (mates) and its 32-bit form
#   tqAdvancingFront, tqGreedyPairing, tqOptimalPairing   step 3: stage 1, the pairing
#   tqLeftoverRepair    step 4: stage 1, the repair of isolated triangles
#   tqAllQuad           step 5: stage 2, from the pairing to the output cells, with
#   tqFlipWalks         (FlipWalks mode) isolated triangles walked until two meet
#   tqQuadFaces         the faces (quads and triangles) of the pairing
#   tqTJoinPaths        which edges are split so that no hanging node is left
#   tqQuadTemplates     how a quad with split sides is cut into quads
#   tqPointPlacement    where the new points go
#   tqSeams             distributed conversion: what the pieces agree on along their seams
#   tqSmoothing         step 6: stage 3, the points moved on the surface for better quads
#   tqVTKInput, tqVTKOutput, tqQualityArrays   the VTK face's input and output
#   tqVTKSeams          the seams' collective calls over vtkMultiProcessController
set(classes
  vtkTriangleToQuadFilter)

set(core
  tqAdvancingFront
  tqAllQuad
  tqCandidatePairs
  tqConvert
  tqFlipWalks
  tqGeometry
  tqGreedyPairing
  tqLeftoverRepair
  tqLocality
  tqMemory
  tqMeshTopology
  tqOptimalPairing
  tqPointPlacement
  tqQualityArrays
  tqQuadFaces
  tqQuadTemplates
  tqSeams
  tqSmoothing
  tqTJoinPaths
  tqVTKInput
  tqVTKOutput
  tqVTKSeams)
set(sources)
set(private_headers
  tqMonitor.h
  tqOptions.h
  tqPairGraph.h)
foreach (name IN LISTS core)
  list(APPEND sources "${name}.cxx")
  list(APPEND private_headers "${name}.h")
endforeach ()

vtk_module_add_module(TriToQuad::Filters
  CLASSES         ${classes}
  SOURCES         ${sources}
  PRIVATE_HEADERS ${private_headers})

# The candidates are scored, and the quality arrays' quads measured, several at a time (four or
# eight where the processor has AVX2 or AVX-512, in functions compiled for it) and must give the
# one-by-one code's values to the last bit: no fused multiply-adds. (-Wno-psabi: the wide lanes
# never cross a call, their functions are inlined into those compiled for the wider instruction
# set.)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(tqCandidatePairs.cxx tqQualityArrays.cxx
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
endif ()

# LEMON (Debian liblemon-dev, Boost licence) for the Optimal strategy; its maximum-weight
# matching is header-only templates, used by tqOptimalPairing.cxx only.
find_path(TRITOQUAD_LEMON_INCLUDE_DIR lemon/matching.h)
if (TRITOQUAD_LEMON_INCLUDE_DIR)
  vtk_module_include(TriToQuad::Filters PRIVATE "${TRITOQUAD_LEMON_INCLUDE_DIR}")
  set_source_files_properties(tqOptimalPairing.cxx PROPERTIES
    COMPILE_DEFINITIONS TRITOQUAD_HAVE_LEMON)
  message(STATUS "TriToQuad: Optimal pairing with LEMON from ${TRITOQUAD_LEMON_INCLUDE_DIR}")
else ()
  message(WARNING "TriToQuad: LEMON not found (liblemon-dev): the Optimal strategy is disabled")
endif ()
