# A downstream project: finds the installed TriToQuad package and runs the filter.
cmake_minimum_required(VERSION 3.16)
project(TriToQuadDownstream CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(TriToQuad REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersSources)

add_executable(downstream downstream.cxx)
target_link_libraries(downstream PRIVATE TriToQuad::Filters VTK::CommonCore VTK::CommonDataModel
  VTK::FiltersSources)
