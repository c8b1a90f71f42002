# Run by cpack for each generator (CPACK_PROJECT_CONFIG_FILE in cmake/packaging.cmake). The
# unit's ExecStart and the boards folder compiled into skinrender name the prefix the tree was
# configured with; a package that installs them elsewhere would start a binary that is not there.
if(CPACK_GENERATOR STREQUAL "DEB" AND
   NOT CPACK_SKIN_CONFIGURED_PREFIX STREQUAL CPACK_PACKAGING_INSTALL_PREFIX)
  message(FATAL_ERROR
    "skin-es: this tree is configured for CMAKE_INSTALL_PREFIX=${CPACK_SKIN_CONFIGURED_PREFIX} "
    "but the package installs to ${CPACK_PACKAGING_INSTALL_PREFIX}: reconfigure with "
    "-DCMAKE_INSTALL_PREFIX=${CPACK_PACKAGING_INSTALL_PREFIX} and build (scripts/package_test.sh "
    "does)")
endif()
