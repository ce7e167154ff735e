# The plugin only wraps the TriToQuad::Filters module built by the top level.
paraview_add_plugin(TriToQuadPlugin
  VERSION            "${PROJECT_VERSION}"
  MODULES            TriToQuad::Filters
  SERVER_MANAGER_XML TriToQuad.xml)
