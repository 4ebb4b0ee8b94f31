# Checks of deploy/ (Dockerfile, docker-compose.yml, k8s/) that need no Docker engine: see
# check_deploy.py. They run Debian tools (apt-cache, dpkg-query, readelf, ldd, docker-compose);
# a check whose tool is missing is not registered, and configure says why.
set(FROGGER_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Debian's Python 3 for the client tests")
set(frogger_check_deploy ${FROGGER_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy.py)

function(frogger_add_deploy_test name)
  add_test(NAME ${name} COMMAND ${frogger_check_deploy} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "deploy" SKIP_RETURN_CODE 77 TIMEOUT 120)
endfunction()

frogger_add_deploy_test(deploy_dockerfile dockerfile)
frogger_add_deploy_test(deploy_k8s_manifests k8s)

find_program(FROGGER_DOCKER_COMPOSE docker-compose)
if(FROGGER_DOCKER_COMPOSE)
  frogger_add_deploy_test(deploy_compose_config compose)
else()
  message(STATUS "tests/unit/deploy: deploy_compose_config skipped (apt-get install docker-compose)")
endif()

find_program(FROGGER_APT_CACHE apt-cache)
find_program(FROGGER_DPKG_QUERY dpkg-query)
find_program(FROGGER_READELF readelf)
if(NOT FROGGER_APT_CACHE OR NOT FROGGER_DPKG_QUERY OR NOT FROGGER_READELF)
  message(STATUS "tests/unit/deploy: package checks skipped (not a Debian system with binutils)")
  return()
endif()
frogger_add_deploy_test(deploy_dockerfile_packages packages)
# The binaries the runtime image ships: their shared libraries must all be installed there.
set(frogger_runtime_binaries)
foreach(target frogger-server frogger)
  if(TARGET ${target})
    list(APPEND frogger_runtime_binaries $<TARGET_FILE:${target}>)
  endif()
endforeach()
if(frogger_runtime_binaries AND NOT FROGGER_SANITIZE)  # ASan adds libasan/libubsan
  frogger_add_deploy_test(deploy_runtime_libraries libraries ${frogger_runtime_binaries})
endif()
