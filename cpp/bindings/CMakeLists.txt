# The private extension dexplore._core: thin type adaptation only.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB _bind_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
pybind11_add_module(_core MODULE ${_bind_sources})
target_link_libraries(_core PRIVATE dexplore::all)
target_compile_definitions(_core PRIVATE DEXPLORE_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION dexplore)
