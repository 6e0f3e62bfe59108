# cmake --install: headers under include/intent (the repository's intent/ folder: #include <intent/irl/maxent.hpp>),
# the static libraries with an exported intentConfig.cmake (namespace
# intent::), `intent` in bin/ and `intent-torch` in libexec/intent/, where
# `intent` looks for it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(INTENT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/intent)
set(INTENT_EXPORTED_LIBRARIES
  intent_common:common intent_worlds:worlds intent_irl:irl intent_planning:planning
  intent_torch_common:torch_common intent_mandril:mandril intent_goals:goals intent_eval:eval)
set(targets)
foreach(pair IN LISTS INTENT_EXPORTED_LIBRARIES)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 target)
  list(GET pair 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND targets ${target})
endforeach()
install(TARGETS ${targets} EXPORT intentTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY intent DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/intent/common/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intent/common)
install(EXPORT intentTargets NAMESPACE intent:: DESTINATION ${INTENT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/intentConfig.cmake.in ${CMAKE_BINARY_DIR}/intentConfig.cmake
                              INSTALL_DESTINATION ${INTENT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/intentConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/intentConfig.cmake ${CMAKE_BINARY_DIR}/intentConfigVersion.cmake
        DESTINATION ${INTENT_INSTALL_CMAKEDIR})
install(TARGETS intent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS intent-torch RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/intent)
