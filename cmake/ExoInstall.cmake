# cmake --install and the .deb (cpack -G DEB): the programs to <prefix>/bin, resources/ and
# the shipped models with their cards to <prefix>/share/exobalance, where the programs look
# first (core/install/data_dirs.h). Training checkpoints and logs (models/*/training) are the
# research chain's, not the clinic's, and stay in the repository.
set(EXO_PROGRAMS exobalance exobalance-cli exobalance-drive-sim)
if(TARGET exobalance-lab)
  list(APPEND EXO_PROGRAMS exobalance-lab)
endif()
install(TARGETS ${EXO_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/exobalance/resources)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/exobalance/models
  FILES_MATCHING PATTERN "*.policy" PATTERN "*.model" PATTERN "*.md" PATTERN "*.json"
  PATTERN "training" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME exobalance)
set(CPACK_PACKAGE_VENDOR "ExoBalance")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Exoskeleton balance training: sessions in MuJoCo or on CiA 402 drives, clinical record, reports")
set(CPACK_PACKAGE_INSTALL_DIRECTORY exobalance)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ExoBalance developers")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# the Debian packages of the shared libraries the programs link (Qt 6, MuJoCo, OSMesa, SQLite)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
