find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer folder (tests/<layer>/test_*.cpp).
foreach(layer core track vehicle contact excitation solver simulation analysis io cli examples integration regression seed002 reliability)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  if(_tests)
    add_executable(test_${layer} ${_tests})
    target_link_libraries(test_${layer} PRIVATE raildyn_commands GTest::gtest_main)
    target_compile_definitions(test_${layer} PRIVATE
      RAILDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      RAILDYN_CLI="$<TARGET_FILE:raildyn>")
    add_dependencies(test_${layer} raildyn)
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "RAILDYN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
  endif()
endforeach()
