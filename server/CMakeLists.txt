# The gRPC grasp server.
#   frogger_server_core: everything but main() — config, registry, worker pool, service, metrics,
#                        the engine-backed solver (tests start it in-process, also with their
#                        own CandidateSolver);
#   frogger-server:      the executable.
find_package(gRPC CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)
# Debian's libcpp-httplib-dev ships httplib.h with the definitions compiled into
# libcpp-httplib.so and no CMake package.
find_path(FROGGER_HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(FROGGER_HTTPLIB_LIBRARY cpp-httplib REQUIRED)

add_library(frogger_server_core STATIC
  bearer_auth.cpp
  candidate_solver.cpp
  content_hash.cpp
  engine_candidate_solver.cpp
  engine_result_conversion.cpp
  error_details.cpp
  grasp_server.cpp
  grasp_service.cpp
  grasp_simulator.cpp
  metrics_endpoint.cpp
  model_registry.cpp
  parse_error_interceptor.cpp
  proto_conversions.cpp
  refine_settings.cpp
  memory_estimates.cpp
  scene_cache.cpp
  scene_pool.cpp
  server_config.cpp
  server_metrics.cpp
  worker_pool.cpp)
target_include_directories(frogger_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(frogger_server_core SYSTEM PRIVATE ${FROGGER_HTTPLIB_INCLUDE_DIR})
target_link_libraries(frogger_server_core
  PUBLIC frogger_proto frogger_refine frogger_robot frogger_object frogger_common gRPC::grpc++ spdlog::spdlog
         Threads::Threads
  PRIVATE frogger_warnings gRPC::grpc++_reflection OpenSSL::Crypto CLI11::CLI11 ${FROGGER_HTTPLIB_LIBRARY}
          nlohmann_json::nlohmann_json)

# Evaluate's physics check (EvaluateRequest.simulation) when engine/sim is built; without it
# the server answers such requests UNIMPLEMENTED.
# Render's pictures too when engine/sim's offscreen renderer is built (OSMesa, libpng); without
# it Render answers UNIMPLEMENTED.
if(TARGET frogger_sim)
  target_link_libraries(frogger_server_core PRIVATE frogger_sim)
  set(frogger_simulator_definitions FROGGER_WITH_SIM=1)
  if(TARGET frogger_sim_render)
    target_link_libraries(frogger_server_core PRIVATE frogger_sim_render)
    list(APPEND frogger_simulator_definitions FROGGER_WITH_RENDER=1)
  endif()
  set_source_files_properties(grasp_simulator.cpp PROPERTIES COMPILE_DEFINITIONS "${frogger_simulator_definitions}")
endif()

add_executable(frogger-server main.cpp)
target_link_libraries(frogger-server PRIVATE frogger_server_core frogger_warnings)
install(TARGETS frogger-server RUNTIME DESTINATION bin)
