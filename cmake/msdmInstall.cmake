# cmake --install: the three tools, the libraries with their headers, the shipped inputs
# (share/msdm: cases/ and validation/*.toml, where the installed tools look for their defaults)
# and the docs, and a package configuration so that find_package(msdm) works downstream
# (tested by msdm_install_downstream).
include(CMakePackageConfigHelpers)

set(msdm_libraries msdm_core msdm_reports msdm_runner msdm_build_flags)
set(msdm_tools msdm)
if(MSDM_WITH_FEM)
  list(APPEND msdm_libraries msdm_fem msdm_validation)
  list(APPEND msdm_tools msdm-fem msdm-validate)
endif()
set_target_properties(msdm_core PROPERTIES EXPORT_NAME core)
set_target_properties(msdm_reports PROPERTIES EXPORT_NAME reports)
set_target_properties(msdm_runner PROPERTIES EXPORT_NAME runner)
# Only the warning and floating-point flags of this build; a consumer's code does not get them
# (it is linked privately, so the export needs it but passes nothing on).
set_target_properties(msdm_build_flags PROPERTIES EXPORT_NAME build_flags)
if(MSDM_WITH_FEM)
  set_target_properties(msdm_fem PROPERTIES EXPORT_NAME fem)
  set_target_properties(msdm_validation PROPERTIES EXPORT_NAME validation)
endif()

install(TARGETS ${msdm_libraries} EXPORT msdmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${msdm_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY msdm/include/msdm reports/include/msdm_reports runner/include/msdm_runner
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(MSDM_WITH_FEM)
  install(DIRECTORY fem_reference/include/msdm_fem validation/include/msdm_validation
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(DIRECTORY cases DESTINATION ${CMAKE_INSTALL_DATADIR}/msdm)
install(DIRECTORY validation/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msdm/validation
        FILES_MATCHING PATTERN "*.toml" PATTERN "src" EXCLUDE PATTERN "include" EXCLUDE
        PATTERN "tools" EXCLUDE PATTERN "tests" EXCLUDE)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE CHANGELOG.md CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT msdmTargets NAMESPACE msdm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msdm)
string(REPLACE ";" " " MSDM_VTK_COMPONENTS_SPACED "${MSDM_VTK_COMPONENTS}")
if(MSDM_WITH_FEM)
  set(MSDM_WITH_FEM_BOOL TRUE)
else()
  set(MSDM_WITH_FEM_BOOL FALSE)
endif()
configure_package_config_file(cmake/msdmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/msdmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msdm
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/msdmConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/msdmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/msdmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msdm)
