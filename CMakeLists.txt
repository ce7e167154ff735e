cmake_minimum_required(VERSION 3.16)
project(TriToQuad
  VERSION 0.1.0
  DESCRIPTION "Triangle-to-quad mesh conversion as a VTK filter and ParaView plugin"
  LANGUAGES C CXX)

# Two build modes from one tree (ParaView's ComplexPluginArchitecture pattern): the VTK module is
# always built here with vtk_module_scan/vtk_module_build; with ParaView the plugin wraps it.
option(TRITOQUAD_USE_PARAVIEW "Build the ParaView plugin and its tests (needs ParaView's CMake package)" ON)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(TRITOQUAD_WRAP_PYTHON "Wrap the VTK module for Python when the VTK build supports it" ON)
option(TRITOQUAD_FUZZ "Build the module with ASan/UBSan and the libFuzzer target (clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# Installed binaries find libTriToQuadFilters relative to themselves: from bin/, from lib/, and
# from lib/paraview-5.11/plugins/TriToQuadPlugin/ or lib/python3.x/site-packages/tritoquad/.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN;$ORIGIN/../../..")

# The VTK modules the library, the tools and the tests use.
set(tritoquad_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonSystem
  FiltersCore FiltersGeneral FiltersGeometry FiltersModeling FiltersSources FiltersVerdict
  IOCore IOGeometry IOLegacy IOPLY IOXML)

if (TRITOQUAD_USE_PARAVIEW)
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
  set(tritoquad_have_python "${PARAVIEW_USE_PYTHON}")
  # ParaView's find_package brings its VTK; ask it for the modules used outside the plugin.
  find_package(VTK REQUIRED COMPONENTS ${tritoquad_vtk_components})
else ()
  # Asking for VTK's Python components also brings the Python3 targets its wrapping needs.
  find_package(VTK 9.1 REQUIRED COMPONENTS ${tritoquad_vtk_components}
    OPTIONAL_COMPONENTS Python WrappingPythonCore)
  set(tritoquad_have_python OFF)
  if (VTK_WRAP_PYTHON AND TARGET VTK::WrappingPythonCore)
    set(tritoquad_have_python ON)
  endif ()
endif ()
message(STATUS "TriToQuad: VTK ${VTK_VERSION}, ParaView plugin: ${TRITOQUAD_USE_PARAVIEW}")

if (TRITOQUAD_FUZZ)
  # Sanitize the module too, so that the fuzzer sees its memory errors and undefined behaviour.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif ()

# The filter module: TriToQuad::Filters.
vtk_module_scan(
  MODULE_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  REQUEST_MODULES   TriToQuad::Filters
  PROVIDES_MODULES  tritoquad_modules
  ENABLE_TESTS      OFF)
vtk_module_build(
  MODULES             ${tritoquad_modules}
  INSTALL_EXPORT      TriToQuad
  INSTALL_HEADERS     ON
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/TriToQuad"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/TriToQuad"
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           "${PROJECT_VERSION_MAJOR}")

# Python wrapping, so that `from tritoquad import vtkTriangleToQuadFilter` works in pvpython and
# in /usr/bin/python3 scripts (PYTHONPATH pointing at the site-packages directory below).
set(tritoquad_python_destination "")
if (TRITOQUAD_WRAP_PYTHON AND tritoquad_have_python)
  vtk_module_python_default_destination(tritoquad_python_destination)
  vtk_module_wrap_python(
    MODULES             ${tritoquad_modules}
    INSTALL_EXPORT      TriToQuadPython
    INSTALL_HEADERS     OFF
    PYTHON_PACKAGE      "tritoquad"
    MODULE_DESTINATION  "${tritoquad_python_destination}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/TriToQuad"
    TARGET              TriToQuad::Python
    BUILD_STATIC        OFF)
  # Make `import tritoquad` find the wrapped module and its __init__.py.
  file(WRITE "${CMAKE_BINARY_DIR}/${tritoquad_python_destination}/tritoquad/__init__.py"
    "\"\"\"TriToQuad: triangle-to-quad mesh conversion.\"\"\"\nfrom .TriToQuadFilters import *\n")
  install(FILES "${CMAKE_BINARY_DIR}/${tritoquad_python_destination}/tritoquad/__init__.py"
    DESTINATION "${tritoquad_python_destination}/tritoquad")
endif ()

# The ParaView plugin only names the module.
if (TRITOQUAD_USE_PARAVIEW)
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    ENABLE_BY_DEFAULT ON
    PROVIDES_PLUGINS  tritoquad_plugins
    REQUIRES_MODULES  tritoquad_plugin_required_modules)
  paraview_plugin_build(
    RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS_FILE_NAME    "TriToQuad.plugins.xml"
    TARGET               TriToQuad::Plugins
    INSTALL_EXPORT       TriToQuadPlugins
    CMAKE_DESTINATION    "${CMAKE_INSTALL_LIBDIR}/cmake/TriToQuad"
    PLUGINS              ${tritoquad_plugins})
endif ()

# The command-line tool.
add_subdirectory(Filters/Tool)

set(tritoquad_plugin_dir "")
if (TRITOQUAD_USE_PARAVIEW)
  set(tritoquad_plugin_dir "${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TriToQuadPlugin")
endif ()

# Package config for downstream projects: find_package(TriToQuad) then link TriToQuad::Filters.
include(CMakePackageConfigHelpers)
configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/TriToQuadConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/TriToQuadConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/TriToQuad")
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/TriToQuadConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/TriToQuadConfig.cmake"
  "${CMAKE_BINARY_DIR}/TriToQuadConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/TriToQuad")
install(DIRECTORY Data/ DESTINATION "${CMAKE_INSTALL_DATADIR}/TriToQuad/Data"
  FILES_MATCHING PATTERN "*.vtp" PATTERN "*.stl" PATTERN "*.obj")

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
