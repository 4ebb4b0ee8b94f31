# frogger-server as a container: build on Debian bookworm with the -dev packages, run on
# bookworm-slim with only the shared libraries the binaries link.
#
#   docker build -f deploy/Dockerfile -t frogger-server .          (from the repository root)
#   docker run --rm --read-only --cap-drop ALL --security-opt no-new-privileges \
#     -e FROGGER_AUTH_TOKEN="$(openssl rand -hex 32)" -p 50051:50051 -p 9464:9464 frogger-server
#
# The runtime image runs as the unprivileged user 10001 and needs no writable file system
# (read-only root works as is). TLS: mount the files and add --tls-cert/--tls-key (see
# deploy/docker-compose.yml and deploy/k8s/README.md).
#
# tests/unit/deploy checks that every package installed here exists in bookworm and that the
# runtime stage lists the package of every shared library frogger-server links.

# ---------------------------------------------------------------------------------------------
FROM debian:bookworm AS build

WORKDIR /src
# The dependency script alone first: its layer (the slow apt part) survives source changes.
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN ./deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DFROGGER_BUILD_TESTS=OFF -DFROGGER_BUILD_BENCHMARKS=OFF \
    && cmake --build /build -j "$(nproc)" --target frogger-server frogger \
    && install -D -m 0755 /build/server/frogger-server /out/usr/local/bin/frogger-server \
    && install -D -m 0755 /build/client/cli/frogger /out/usr/local/bin/frogger \
    && mkdir -p /out/usr/local/share/frogger \
    && cp -r assets /out/usr/local/share/frogger/assets \
    && cp -r proto /out/usr/local/share/frogger/proto \
    && cp -r client/python /tmp/python-client \
    && FROGGER_PROTO_DIR=/src/proto python3 -m pip wheel --no-build-isolation --no-deps --no-index \
        -w /tmp/wheels /tmp/python-client \
    && mkdir -p /out-python/opt/frogger/python \
    && python3 -m zipfile -e /tmp/wheels/frogger_client-*.whl /out-python/opt/frogger/python \
    && cp -r client/python/examples /out-python/opt/frogger/python/

# ---------------------------------------------------------------------------------------------
FROM debian:bookworm-slim AS runtime

# runtime-packages: one per shared library of frogger-server and frogger (the list the deploy
# test compares with ldd); their dependencies come with them. MuJoCo, OSMesa and libpng are the
# CLI's `simulate` and `render` (engine/sim).
RUN apt-get update \
    && apt-get install -y --no-install-recommends \
        libgrpc++1.51 \
        libgrpc29 \
        libprotobuf32 \
        libabsl20220623 \
        libssl3 \
        libfcl0.7 \
        libccd2 \
        liburdfdom-model3.0 \
        libtinyxml2-9 \
        libminizip1 \
        libassimp5 \
        libqhull-r8.0 \
        libnlopt0 \
        libspdlog1.10 \
        libfmt9 \
        libcpp-httplib0.11 \
        libmujoco2.2.2 \
        libosmesa6 \
        libpng16-16 \
        libstdc++6 \
        libgcc-s1 \
        libc6 \
    && rm -rf /var/lib/apt/lists/*

# A fixed, unprivileged user: the server needs no root and writes nothing.
RUN groupadd --system --gid 10001 frogger \
    && useradd --system --uid 10001 --gid frogger --no-create-home --shell /usr/sbin/nologin frogger

COPY --from=build /out/ /
ENV FROGGER_ASSETS_DIR=/usr/local/share/frogger/assets

USER 10001:10001
# gRPC API, Prometheus metrics (GET /metrics).
EXPOSE 50051 9464

# The gRPC health service (grpc.health.v1), asked by the CLI.
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s --retries=3 \
    CMD ["frogger", "health", "--server", "127.0.0.1:50051"]

ENTRYPOINT ["frogger-server"]
# Inside a container listen on every interface (the default is loopback only). Without
# FROGGER_AUTH_TOKEN the server logs a warning that anyone reaching the port may use it.
CMD ["--address", "0.0.0.0:50051", "--metrics-address", "0.0.0.0:9464"]

# ---------------------------------------------------------------------------------------------
# The example learning pipeline (client/python) as a client container: `docker build --target
# pipeline`, or the compose file's `pipeline` profile. The frogger_client wheel (pure Python, its
# stubs generated in the build stage) is unpacked into /opt/frogger/python.
FROM debian:bookworm-slim AS pipeline

RUN apt-get update \
    && apt-get install -y --no-install-recommends python3 python3-grpcio python3-protobuf python3-numpy \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 frogger \
    && useradd --system --uid 10001 --gid frogger --no-create-home --shell /usr/sbin/nologin frogger
COPY --from=build /out-python/ /
ENV PYTHONPATH=/opt/frogger/python PYTHONDONTWRITEBYTECODE=1
USER 10001:10001
ENTRYPOINT ["/usr/bin/python3", "/opt/frogger/python/examples/learning_pipeline.py"]
CMD ["--target", "dns:///frogger:50051"]
