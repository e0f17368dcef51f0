find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder tests/<folder>/test_*.cpp. A layer's tests
# link only that layer's library (and, through it, the layers below), so a
# test that needs an upper layer fails to link; scripts/check-layers.sh checks
# their includes. The whole-program folders link the command layer.
set(_layer_tests core track vehicle contact excitation analysis solver simulation io)
set(_program_tests cli examples integration reliability seed002 regression)
foreach(folder ${_layer_tests} ${_program_tests})
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  if(NOT _tests)
    continue()
  endif()
  add_executable(test_${folder} ${_tests})
  if(folder IN_LIST _layer_tests)
    target_link_libraries(test_${folder} PRIVATE raildyn_${folder} GTest::gtest_main)
  else()
    target_link_libraries(test_${folder} PRIVATE raildyn_commands GTest::gtest_main)
  endif()
  # nlohmann_json is header-only; the tests read the JSON the CLI writes.
  target_link_libraries(test_${folder} PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${folder} PRIVATE
    RAILDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RAILDYN_PROJECT_VERSION="${PROJECT_VERSION}"
    RAILDYN_CLI="$<TARGET_FILE:raildyn>")
  add_dependencies(test_${folder} raildyn)
  # The full-length example runs carry the label "long" (`ctest -LE long` skips them; CI runs everything).
  set(_labels ${folder})
  if(folder STREQUAL "regression")
    set(_labels long)
  endif()
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RAILDYN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp" LABELS "${_labels}")
endforeach()
