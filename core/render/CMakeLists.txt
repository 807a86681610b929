# exo::render — offscreen MuJoCo rendering through OSMesa (software GL) and a PNG writer.
# Kept apart from exo::sim so that only the targets that draw link OSMesa.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET osmesa)
endif()
find_library(EXO_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
find_path(EXO_OSMESA_INCLUDE_DIR GL/osmesa.h HINTS ${OSMESA_INCLUDE_DIRS} REQUIRED)

exo_add_library(render offscreen_renderer.cpp png_writer.cpp gl_proc_address.cpp)
target_include_directories(exo_render PRIVATE ${EXO_OSMESA_INCLUDE_DIR})
target_link_libraries(exo_render PUBLIC mujoco::mujoco PRIVATE ${EXO_OSMESA_LIBRARY} ZLIB::ZLIB)
# the executable must export the interposer so that MuJoCo's dlsym(RTLD_DEFAULT) and libEGL's
# users find it before libEGL's own (see gl_proc_address.h)
target_link_options(exo_render INTERFACE "LINKER:--export-dynamic-symbol=eglGetProcAddress")
target_link_libraries(exo_render PRIVATE ${CMAKE_DL_LIBS})
