# Installs the build into a scratch prefix, then configures, builds and runs a tiny outside
# project that uses find_package(concord) and links concord::core and concord::solvers; and
# runs the installed CLI's pcl-gicp baseline, which it loads as a plugin from the install.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer project failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer project failed (${rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "clique of 3")
  message(FATAL_ERROR "consumer program failed (${rc}): ${out}")
endif()

set(pair "${DATA_DIR}/velodyne_pair")
execute_process(COMMAND "${prefix}/bin/concord" register --source "${pair}/251371071.pcd"
                        --target "${pair}/251370668.pcd" --voxel 0.5 --method pcl-gicp --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"strategy\":\"pcl-gicp\"")
  message(FATAL_ERROR "installed concord could not run pcl-gicp (${rc}): ${err}")
endif()
