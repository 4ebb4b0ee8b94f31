# frogger-server as a docker-compose service (run from the repository root):
#
#   docker-compose -f deploy/docker-compose.yml up -d --build          one server on :50051
#   FROGGER_REPLICAS=3 FROGGER_GRPC_PORTS=50051-50053 FROGGER_METRICS_PORTS=9464-9466 \
#     docker-compose -f deploy/docker-compose.yml up -d --build        three replicas
#   docker-compose -f deploy/docker-compose.yml --profile pipeline up  plus the example pipeline
#
# Settings (environment or an .env file): FROGGER_REPLICAS, FROGGER_GRPC_PORTS,
# FROGGER_METRICS_PORTS (host port or range per replica), FROGGER_BIND (host interface,
# default 127.0.0.1), FROGGER_THREADS, FROGGER_CACHE_MB, FROGGER_CPUS, FROGGER_MEMORY,
# FROGGER_AUTH_TOKEN, FROGGER_LOG_LEVEL.

services:
  frogger:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
      target: runtime
    image: frogger-server:latest
    command:
      - --address=0.0.0.0:50051
      - --metrics-address=0.0.0.0:9464
      - --threads=${FROGGER_THREADS:-4}
      - --cache-mb=${FROGGER_CACHE_MB:-2048}
      - --log-level=${FROGGER_LOG_LEVEL:-info}
    environment:
      # Empty: no authentication. Clients then send "authorization: Bearer <token>".
      FROGGER_AUTH_TOKEN: ${FROGGER_AUTH_TOKEN:-}
    ports:
      - "${FROGGER_BIND:-127.0.0.1}:${FROGGER_GRPC_PORTS:-50051}:50051"
      - "${FROGGER_BIND:-127.0.0.1}:${FROGGER_METRICS_PORTS:-9464}:9464"
    healthcheck:
      test: ["CMD", "frogger", "health", "--server", "127.0.0.1:50051"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 20s
    restart: unless-stopped
    # SIGTERM drains in-flight work (the server's --drain-timeout, 30 s) before exiting.
    stop_grace_period: 35s
    deploy:
      replicas: ${FROGGER_REPLICAS:-1}
      resources:
        limits:
          cpus: "${FROGGER_CPUS:-4}"
          memory: ${FROGGER_MEMORY:-4g}
        reservations:
          cpus: "1"
          memory: 512m

  # The example learning pipeline (client/python/examples/learning_pipeline.py) against the
  # service; only with --profile pipeline. dns:/// resolves every replica (round_robin).
  pipeline:
    profiles: ["pipeline"]
    build:
      context: ..
      dockerfile: deploy/Dockerfile
      target: pipeline
    image: frogger-pipeline:latest
    command: ["--target", "dns:///frogger:50051", "--batches", "8", "--batch-size", "32",
              "--in-flight", "32"]
    environment:
      FROGGER_AUTH_TOKEN: ${FROGGER_AUTH_TOKEN:-}
    depends_on:
      frogger:
        condition: service_healthy
    restart: "no"
