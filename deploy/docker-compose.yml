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
# FROGGER_AUTH_TOKEN, FROGGER_METRICS_TOKEN, FROGGER_LOG_LEVEL.
#
# Token: set FROGGER_AUTH_TOKEN (e.g. `export FROGGER_AUTH_TOKEN=$(openssl rand -hex 32)` or a
# line in .env); every frogger.v1 call must then carry "authorization: Bearer <token>" (health
# stays open, so the healthcheck needs none). The server warns at start-up when it listens on
# every interface without one. FROGGER_METRICS_TOKEN does the same for GET /metrics.
#
# TLS: put server.crt and server.key in a folder and add an override file
# (docker-compose.override.yml, merged automatically):
#   services:
#     frogger:
#       volumes: ["./tls:/etc/frogger/tls:ro"]
#       command: [--address=0.0.0.0:50051, --metrics-address=0.0.0.0:9464,
#                 --tls-cert=/etc/frogger/tls/server.crt, --tls-key=/etc/frogger/tls/server.key]
#       healthcheck: {test: ["CMD-SHELL", "exec 3<>/dev/tcp/127.0.0.1/50051"]}
# (`frogger health` speaks plaintext only, hence the TCP check.)
#
# The container runs as the unprivileged user 10001 with a read-only root file system, no
# capabilities and no privilege escalation; the server writes no files (a small tmpfs /tmp is
# there for libraries that want one).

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
      # Empty: no authentication (a warning in the log). Set: clients send
      # "authorization: Bearer <token>".
      FROGGER_AUTH_TOKEN: ${FROGGER_AUTH_TOKEN:-}
      FROGGER_METRICS_TOKEN: ${FROGGER_METRICS_TOKEN:-}
    user: "10001:10001"
    read_only: true
    tmpfs:
      - /tmp:size=16m,mode=1777
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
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
    # SIGTERM: health NOT_SERVING, serving on for --drain-seconds (5 s), then in-flight calls
    # get --drain-timeout (20 s) before they are cancelled; a second signal exits at once.
    stop_grace_period: 30s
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
    user: "10001:10001"
    read_only: true
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    depends_on:
      frogger:
        condition: service_healthy
    restart: "no"
