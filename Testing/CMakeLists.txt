# C++ tests (GoogleTest) run in both build modes; the ParaView tests only with the plugin.
find_package(GTest REQUIRED)
find_package(Boost REQUIRED) # Boost.Graph's Edmonds maximum matching, the tests' reference
include(GoogleTest)

add_executable(TriToQuadTests
  Cxx/TestHelpers.cxx
  Cxx/TestStage1.cxx
  Cxx/TestStage2.cxx)
target_link_libraries(TriToQuadTests PRIVATE
  TriToQuad::Filters GTest::gtest_main Boost::headers
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  VTK::FiltersGeneral VTK::FiltersModeling VTK::FiltersSources VTK::FiltersVerdict VTK::IOXML
  VTK::IOGeometry)
# The tests drive the algorithm's steps directly too (the tq*.h headers are not installed).
target_include_directories(TriToQuadTests PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_compile_definitions(TriToQuadTests PRIVATE
  "TRITOQUAD_DATA_DIR=\"${PROJECT_SOURCE_DIR}/Data\"")
gtest_discover_tests(TriToQuadTests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "cxx")
