# Installs the Node check's dependencies from package-lock.json into WORK_DIR (the build tree,
# never the source tree) with `npm ci`; skipped when the installed lock file is current.
# Usage: cmake -DSOURCE_DIR=... -DWORK_DIR=... -DNPM=... -P npm_ci.cmake
file(MAKE_DIRECTORY ${WORK_DIR})
foreach(name package.json package-lock.json refine_check.js)
  configure_file(${SOURCE_DIR}/${name} ${WORK_DIR}/${name} COPYONLY)
endforeach()
set(stamp ${WORK_DIR}/node_modules/.package-lock.json)
if(EXISTS ${stamp})
  file(SHA256 ${SOURCE_DIR}/package-lock.json wanted)
  if(EXISTS ${WORK_DIR}/installed.sha256)
    file(READ ${WORK_DIR}/installed.sha256 installed)
    if(installed STREQUAL wanted)
      message(STATUS "node_modules up to date")
      return()
    endif()
  endif()
endif()
# --prefer-offline: use the npm cache when it has the packages (CI caches ~/.npm).
execute_process(COMMAND ${NPM} ci --prefer-offline --no-audit --no-fund
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "npm ci failed (${result}): is the npm registry or cache reachable?")
endif()
file(SHA256 ${SOURCE_DIR}/package-lock.json installed)
file(WRITE ${WORK_DIR}/installed.sha256 ${installed})
