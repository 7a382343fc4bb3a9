# Installation: the shared library, the public headers, a CMake package (mofbConfig.cmake
# with a SameMajorVersion version file) and a pkg-config file, under GNUInstallDirs paths.
include(CMakePackageConfigHelpers)

install(TARGETS mofb EXPORT mofbTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/mofb.h include/mofb.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/mofb/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mofb
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/mofb/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mofb)

set(MOFB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mofb)
install(EXPORT mofbTargets NAMESPACE mofb:: DESTINATION ${MOFB_CMAKE_DIR})
configure_package_config_file(cmake/mofbConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mofbConfig.cmake INSTALL_DESTINATION ${MOFB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mofbConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mofbConfig.cmake ${PROJECT_BINARY_DIR}/mofbConfigVersion.cmake
  DESTINATION ${MOFB_CMAKE_DIR})

configure_file(cmake/mofb.pc.in ${PROJECT_BINARY_DIR}/mofb.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/mofb.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
