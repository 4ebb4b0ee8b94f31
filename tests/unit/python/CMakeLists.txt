# The Python client (client/python) against live frogger-server processes on loopback, and a
# second gRPC stack (Node.js @grpc/grpc-js) for interoperability. The tests start their own
# servers from $<TARGET_FILE:frogger-server>. They need Debian's python3-grpcio,
# python3-protobuf, python3-numpy (and nodejs + npm for the Node check); without them the tests
# are not registered and configure says why. FROGGER_WITH_SIM (1 when the server is built with
# the MuJoCo physics check) tells the tests what the build must answer; nothing is skipped for a
# missing feature (an UNIMPLEMENTED Refine, or Evaluate's simulation in a MuJoCo build, fails).
set(FROGGER_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Debian's Python 3 for the client tests")

get_property(frogger_python_client_seen GLOBAL PROPERTY FROGGER_PYTHON_CLIENT_SEEN SET)
if(NOT frogger_python_client_seen)
  # client/CMakeLists.txt does not (yet) add client/python: add it here, once.
  add_subdirectory(${PROJECT_SOURCE_DIR}/client/python ${PROJECT_BINARY_DIR}/client/python)
endif()
get_property(frogger_python_stubs_dir GLOBAL PROPERTY FROGGER_PYTHON_STUBS_DIR)
if(NOT TARGET frogger_python_stubs OR NOT TARGET frogger-server)
  message(STATUS "tests/unit/python: skipped (no Python stubs or no frogger-server target)")
  return()
endif()
execute_process(COMMAND ${FROGGER_PYTHON3} -c
                  "import grpc, google.protobuf, numpy, importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ('pip', 'setuptools', 'wheel', 'venv')))"
                RESULT_VARIABLE frogger_python_modules_missing OUTPUT_QUIET ERROR_QUIET)
if(frogger_python_modules_missing)
  message(STATUS "tests/unit/python: skipped (${FROGGER_PYTHON3} lacks grpc, protobuf, numpy, pip,"
                 " setuptools or venv: apt-get install python3-grpcio python3-protobuf"
                 " python3-numpy python3-pip python3-setuptools python3-wheel python3-venv)")
  return()
endif()

# The tests run where a newcomer would: the frogger_client wheel built from client/python
# (stubs generated from proto/ at package build time), installed with pip into a fresh venv with
# --system-site-packages, imported from outside the source tree (make_venv.sh, the fixture).
set(frogger_python_work ${CMAKE_CURRENT_BINARY_DIR}/wheel)
set(frogger_python_venv_python ${frogger_python_work}/venv/bin/python)
add_test(NAME python_client_wheel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_venv.sh ${PROJECT_SOURCE_DIR} ${frogger_python_work}
                 ${FROGGER_PYTHON3})
set_tests_properties(python_client_wheel PROPERTIES
  FIXTURES_SETUP frogger_python_venv LABELS "python;integration" TIMEOUT 300
  RESOURCE_LOCK frogger_python_wheel)

set(frogger_python_env
  "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
  "FROGGER_PYTHON_EXAMPLES=${PROJECT_SOURCE_DIR}/client/python/examples"
  "FROGGER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FROGGER_PYTHON_VENV=${frogger_python_work}/venv"
  "FROGGER_SERVER=$<TARGET_FILE:frogger-server>"
  "FROGGER_ASSETS_DIR=${FROGGER_ASSETS_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")
if(TARGET frogger)
  list(APPEND frogger_python_env "FROGGER_CLI=$<TARGET_FILE:frogger>")
endif()
if(TARGET frogger_sim)
  list(APPEND frogger_python_env "FROGGER_WITH_SIM=1")
else()
  list(APPEND frogger_python_env "FROGGER_WITH_SIM=0")
endif()
if(TARGET frogger_sim_render)
  list(APPEND frogger_python_env "FROGGER_WITH_RENDER=1")
else()
  list(APPEND frogger_python_env "FROGGER_WITH_RENDER=0")
endif()

# frogger_add_python_test(<name> <script> [LABELS ...] [FIXTURES ...])
function(frogger_add_python_test name script)
  cmake_parse_arguments(ARG "" "" "LABELS;FIXTURES;ENV" ${ARGN})
  # (through cmake -E env: the venv python exists only once the fixture has run)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E env ${frogger_python_venv_python}
                                ${CMAKE_CURRENT_SOURCE_DIR}/${script}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${frogger_python_env};${ARG_ENV}"
    LABELS "python;integration;${ARG_LABELS}"
    SKIP_RETURN_CODE 77
    TIMEOUT 120
    FIXTURES_REQUIRED "frogger_python_venv;${ARG_FIXTURES}")
endfunction()

frogger_add_python_test(python_client test_client.py)
frogger_add_python_test(python_client_fake_server test_client_fake_server.py)
frogger_add_python_test(python_scale_out test_scale_out.py)
frogger_add_python_test(python_client_adversarial test_client_adversarial.py)
frogger_add_python_test(python_client_async test_client_async.py)
frogger_add_python_test(python_client_observations test_client_observations.py)
frogger_add_python_test(python_reregistration test_reregistration.py)

# The Node.js check installs @grpc/grpc-js and @grpc/proto-loader from the lock file into the
# build tree (npm ci; the npm cache makes later runs offline), as a fixture of its test.
find_program(FROGGER_NODE node)
find_program(FROGGER_NPM npm)
if(NOT FROGGER_NODE OR NOT FROGGER_NPM)
  message(STATUS "tests/unit/python: python_node_interop skipped (no node/npm: "
                 "apt-get install nodejs npm)")
  return()
endif()
set(frogger_node_dir ${CMAKE_CURRENT_BINARY_DIR}/node)
add_test(NAME python_node_install
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/node
                 -DWORK_DIR=${frogger_node_dir} -DNPM=${FROGGER_NPM}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/node/npm_ci.cmake)
set_tests_properties(python_node_install PROPERTIES
  FIXTURES_SETUP frogger_node_modules LABELS "python;integration" TIMEOUT 300)
frogger_add_python_test(python_node_interop test_node_interop.py
  FIXTURES frogger_node_modules
  ENV "FROGGER_NODE=${FROGGER_NODE};FROGGER_NODE_DIR=${frogger_node_dir};FROGGER_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto")
