# exo::install — where the programs find resources/ and models/: installed next to the
# executable (share/exobalance), else in the source tree (a build tree's programs). STL only.
exo_add_library(install data_dirs.cpp)
target_compile_definitions(exo_install PRIVATE
  EXO_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
  EXO_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
