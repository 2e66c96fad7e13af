# ctest "package": installs the build into a scratch prefix, then configures, builds and runs
# tests/package/consumer against it the way a user's project would (find_package(xsr)).
#   cmake -DXSR_BUILD=<build dir> -DXSR_SOURCE=<source dir> -P run.cmake
set(work ${XSR_BUILD}/package-test)
file(REMOVE_RECURSE ${work})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
step(${CMAKE_COMMAND} --install ${XSR_BUILD} --prefix ${work}/prefix)
step(${CMAKE_COMMAND} -S ${XSR_SOURCE}/tests/package/consumer -B ${work}/build -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_PREFIX_PATH=${work}/prefix)
step(${CMAKE_COMMAND} --build ${work}/build)
step(${work}/build/consumer ${work}/sphere.off)
