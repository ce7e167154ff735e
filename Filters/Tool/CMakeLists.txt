# tritoquad: the command-line converter (reads any mesh format VTK reads, writes by extension).
add_executable(tritoquad tritoquad.cxx)
target_link_libraries(tritoquad PRIVATE
  TriToQuad::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersGeometry VTK::FiltersVerdict
  VTK::IOGeometry VTK::IOLegacy VTK::IOPLY VTK::IOXML)
target_compile_definitions(tritoquad PRIVATE
  "TRITOQUAD_SOURCE_DATA=\"${PROJECT_SOURCE_DIR}/Data\""
  "TRITOQUAD_INSTALLED_DATA=\"${CMAKE_INSTALL_FULL_DATADIR}/TriToQuad/Data\"")
install(TARGETS tritoquad RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
