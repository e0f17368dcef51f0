find_package(benchmark REQUIRED)
# The yardstick (yardstick.hpp) at -O2 like /work/shared/tools/yardstick.c (the
# last -O on the command line wins over Release's -O3), so that its solve
# costs what the tool's does.
add_library(raildyn_bench_yardstick STATIC ${CMAKE_CURRENT_SOURCE_DIR}/yardstick.cpp)
target_link_libraries(raildyn_bench_yardstick PUBLIC benchmark::benchmark fmt::fmt)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/yardstick.cpp PROPERTIES COMPILE_OPTIONS "-O2")
file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${_bench})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE raildyn_commands raildyn_bench_yardstick benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE RAILDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
