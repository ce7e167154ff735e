# C++ tests (GoogleTest) run in both build modes; the ParaView tests only with the plugin.
find_package(GTest REQUIRED)
find_package(Boost REQUIRED) # Boost.Graph's Edmonds maximum matching, the tests' reference
include(GoogleTest)

# Meshes and checks shared by the tests and the benchmarks.
add_library(tritoquad_test_helpers STATIC Cxx/TestHelpers.cxx)
target_link_libraries(tritoquad_test_helpers PUBLIC
  TriToQuad::Filters Boost::headers
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  VTK::FiltersVerdict VTK::IOXML)
target_include_directories(tritoquad_test_helpers PUBLIC
  "${PROJECT_SOURCE_DIR}/Filters" "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_compile_definitions(tritoquad_test_helpers PUBLIC
  "TRITOQUAD_DATA_DIR=\"${PROJECT_SOURCE_DIR}/Data\"")

add_executable(TriToQuadTests
  Cxx/TestCore.cxx
  Cxx/TestStage1.cxx
  Cxx/TestStage2.cxx
  Cxx/TestRealData.cxx
  Cxx/TestQuality.cxx
  Cxx/TestOptimal.cxx
  Cxx/TestSmoothing.cxx
  Cxx/TestLocality.cxx
  Cxx/TestFlipWalks.cxx
  Cxx/TestDistributed.cxx)
target_link_libraries(TriToQuadTests PRIVATE
  tritoquad_test_helpers GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  VTK::FiltersGeneral VTK::FiltersModeling VTK::FiltersSources VTK::FiltersVerdict VTK::IOXML
  VTK::IOGeometry)
# (The helpers library also gives the tests the algorithm's tq*.h headers, which are not
# installed, so that they can drive its steps directly.)
gtest_discover_tests(TriToQuadTests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "cxx")

# Sources are formatted with the project's (VTK's) .clang-format.
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format-14 clang-format)
if (CLANG_FORMAT_EXECUTABLE)
  file(GLOB_RECURSE tritoquad_sources CONFIGURE_DEPENDS
    "${PROJECT_SOURCE_DIR}/Filters/*.h" "${PROJECT_SOURCE_DIR}/Filters/*.cxx"
    "${PROJECT_SOURCE_DIR}/Testing/*.h" "${PROJECT_SOURCE_DIR}/Testing/*.cxx")
  add_test(NAME FormatCheck
    COMMAND "${CLANG_FORMAT_EXECUTABLE}" --dry-run -Werror ${tritoquad_sources})
  set_tests_properties(FormatCheck PROPERTIES LABELS "style")
endif ()

# The command-line tool: the README's main job, and every input format.
find_program(TRITOQUAD_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if (TRITOQUAD_SYSTEM_PYTHON)
  add_test(NAME CommandLine
    COMMAND "${TRITOQUAD_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestCommandLine.py"
      "$<TARGET_FILE:tritoquad>" "${PROJECT_SOURCE_DIR}/Data")
  set_tests_properties(CommandLine PROPERTIES LABELS "tool")
endif ()

# Install, then build and run a downstream project with find_package(TriToQuad).
add_test(NAME DownstreamProject
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Downstream/run.sh" "${CMAKE_BINARY_DIR}"
    "${PROJECT_SOURCE_DIR}" "${TRITOQUAD_USE_PARAVIEW}")
set_tests_properties(DownstreamProject PROPERTIES LABELS "install" TIMEOUT 600)

# The Python-wrapped class in a plain vtkmodules pipeline.
if (tritoquad_python_destination AND TRITOQUAD_SYSTEM_PYTHON)
  add_test(NAME VTKPython
    COMMAND "${TRITOQUAD_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestVTKPython.py"
      "${PROJECT_SOURCE_DIR}/Data")
  set_tests_properties(VTKPython PROPERTIES LABELS "python"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${tritoquad_python_destination}")
endif ()

# ParaView: the plugin in pvpython, and in the GUI under Xvfb. The tests that start an X server
# hold the lock xvfb, one at a time: two `xvfb-run -a` started together can pick the same display,
# and the second then fails with "bad X server connection". Under load a lone Xvfb can still be
# unreachable when its command starts (seen twice in ExamplePictures): xvfb_retry.sh runs the
# command again then, and only then.
find_program(XVFB_RUN_EXECUTABLE NAMES xvfb-run)
set(tritoquad_xvfb sh "${CMAKE_CURRENT_SOURCE_DIR}/xvfb_retry.sh")
if (TRITOQUAD_USE_PARAVIEW)
  find_program(PVPYTHON_EXECUTABLE NAMES pvpython REQUIRED)
  set(tritoquad_plugin_file
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TriToQuadPlugin/TriToQuadPlugin.so")
  add_test(NAME ParaViewPlugin
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPlugin.py" "${tritoquad_plugin_file}"
      "${PROJECT_SOURCE_DIR}/Data")
  set_tests_properties(ParaViewPlugin PROPERTIES LABELS "paraview")

  # The example scripts: convert a file (pvpython), and render the pictures (pvbatch, Xvfb).
  add_test(NAME ExampleConvertFile
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/Examples/convert_file.py" "${tritoquad_plugin_file}"
      "${PROJECT_SOURCE_DIR}/Data/torus.vtp" "${CMAKE_CURRENT_BINARY_DIR}/torus_quads.vtp")
  set_tests_properties(ExampleConvertFile PROPERTIES LABELS "paraview"
    PASS_REGULAR_EXPRESSION "OutputQuads +1152")
  find_program(PVBATCH_EXECUTABLE NAMES pvbatch)
  find_program(MPIRUN_EXECUTABLE NAMES mpirun)
  if (PVBATCH_EXECUTABLE AND MPIRUN_EXECUTABLE)
    # 2, 3 and 4 ranks converting together (oversubscribed on a 2-core machine; mpirun as root
    # needs the OMPI_* switches): the union checked for seams (Python/TestMPI.py).
    foreach (ranks IN ITEMS 2 3 4)
      add_test(NAME ParaViewMPI${ranks}
        COMMAND "${MPIRUN_EXECUTABLE}" --oversubscribe -np ${ranks} "${PVBATCH_EXECUTABLE}"
          "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestMPI.py" "${tritoquad_plugin_file}"
          "${PROJECT_SOURCE_DIR}/Data" "${CMAKE_CURRENT_BINARY_DIR}/MPI${ranks}")
      set_tests_properties(ParaViewMPI${ranks} PROPERTIES LABELS "paraview;mpi" TIMEOUT 300
        PASS_REGULAR_EXPRESSION "ranks ${ranks}: all checks passed"
        FAIL_REGULAR_EXPRESSION "FAILED"
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endforeach ()
  endif ()
  if (PVBATCH_EXECUTABLE AND XVFB_RUN_EXECUTABLE)
    add_test(NAME ExamplePictures
      COMMAND ${tritoquad_xvfb} "${PVBATCH_EXECUTABLE}"
        "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPictures.py"
        "${CMAKE_CURRENT_SOURCE_DIR}/Examples/render_pictures.py" "${tritoquad_plugin_file}"
        "${PROJECT_SOURCE_DIR}/Data" "${CMAKE_CURRENT_BINARY_DIR}/Pictures")
    set_tests_properties(ExamplePictures PROPERTIES LABELS "paraview;pictures" TIMEOUT 600
      RESOURCE_LOCK xvfb)
  endif ()
endif ()

# GUI: a recorded pqevents script applies the filter from the Filters menu, changes a property,
# applies again; ParaView compares the view with the baseline. Two negative twins check that the
# test can fail: a wrong filter name, and a different baseline image (the baseline's sphere
# painted over in the surface's grey, as if drawn without its edges: an image distance of about
# 3700 where the threshold is 1; a picture of another mesh of edges differs by only 0.3 to 1.4).
find_program(PARAVIEW_GUI_EXECUTABLE NAMES paraview)
if (TRITOQUAD_USE_PARAVIEW AND XVFB_RUN_EXECUTABLE AND PARAVIEW_GUI_EXECUTABLE)
  function (tritoquad_gui_test name filter baseline)
    set(TRITOQUAD_GUI_FILTER "${filter}")
    set(TRITOQUAD_GUI_DATA "${PROJECT_SOURCE_DIR}/Data/hemisphere_uniform.vtp")
    set(script "${CMAKE_CURRENT_BINARY_DIR}/GUI/${name}.xml")
    configure_file("${CMAKE_CURRENT_SOURCE_DIR}/GUI/TrianglesToQuads.xml.in" "${script}" @ONLY)
    set(workdir "${CMAKE_CURRENT_BINARY_DIR}/GUI/${name}")
    file(MAKE_DIRECTORY "${workdir}")
    add_test(NAME ${name}
      COMMAND ${tritoquad_xvfb} "${PARAVIEW_GUI_EXECUTABLE}" --dr
        "--plugin-search-paths=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TriToQuadPlugin"
        --plugins=TriToQuadPlugin "--test-script=${script}" "--test-directory=${workdir}"
        "--test-baseline=${CMAKE_CURRENT_SOURCE_DIR}/GUI/Baseline/${baseline}"
        --test-threshold=1 --exit)
    set_tests_properties(${name} PROPERTIES LABELS "gui" TIMEOUT 300 RESOURCE_LOCK xvfb ${ARGN})
  endfunction ()
  tritoquad_gui_test(GUIFiltersMenu TrianglesToQuads TrianglesToQuads.png)
  tritoquad_gui_test(GUIFiltersMenuWrongName TrianglesToQuadsMisspelt TrianglesToQuads.png
    WILL_FAIL TRUE)
  tritoquad_gui_test(GUIFiltersMenuWrongBaseline TrianglesToQuads DifferentImage.png
    WILL_FAIL TRUE)
endif ()

if (TRITOQUAD_FUZZ)
  add_subdirectory(Fuzz)
endif ()

# Benchmark (prints figures; not a test).
add_executable(tritoquad_benchmark Benchmarks/TriToQuadBenchmark.cxx)
target_link_libraries(tritoquad_benchmark PRIVATE tritoquad_test_helpers VTK::CommonSystem)
# The outputs' digests, for identity_check.sh (the same outputs before and after a change).
add_executable(tritoquad_identity Benchmarks/TriToQuadIdentity.cxx)
target_link_libraries(tritoquad_identity PRIVATE tritoquad_test_helpers)
# The leftover repair's steps on given meshes (tqLeftoverRepair.h's RepairReport).
add_executable(tritoquad_repair Benchmarks/TriToQuadRepair.cxx)
target_link_libraries(tritoquad_repair PRIVATE tritoquad_test_helpers TriToQuad::Filters VTK::CommonCore
  VTK::CommonDataModel VTK::IOXML VTK::vtksys)
add_executable(tritoquad_speed Benchmarks/TriToQuadSpeed.cxx)
target_link_libraries(tritoquad_speed PRIVATE tritoquad_test_helpers TriToQuad::Filters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonSystem VTK::FiltersCore VTK::IOXML)
