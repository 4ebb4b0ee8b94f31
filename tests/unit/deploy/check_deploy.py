"""Checks of deploy/ that need no Docker engine or cluster (run by ctest, see CMakeLists.txt):

  dockerfile           the Dockerfile's shape: bookworm stages, a runtime stage that copies
                       the build, runs as a numeric non-root user, exposes both ports, has a
                       HEALTHCHECK, declares no VOLUME (the root file system can be read-only)
  compose              `docker-compose config` accepts deploy/docker-compose.yml, with the
                       settings it documents (replicas, ports, profiles) applied; every
                       container non-root, read-only root, no capabilities, no new
                       privileges; the token from the environment; a grace period longer
                       than the server's drain; the comments say how to turn on TLS
  packages             every package the Dockerfile (and install-deps.sh, its build stage)
                       installs exists in this machine's Debian bookworm archive
  libraries BINARY...  the Dockerfile's runtime stage installs the package of every shared
                       library the binaries link: directly needed ones explicitly, the rest
                       through those packages' dependencies
  k8s                  the Kubernetes manifests have what the deployment relies on, and the
                       hardened defaults: runAsNonRoot, readOnlyRootFilesystem, no privilege
                       escalation, capabilities drop ALL, automountServiceAccountToken false,
                       the token from a Secret (secretKeyRef), a NetworkPolicy for the pods,
                       readiness on the frogger.v1.GraspService health, a grace period longer
                       than the drain; README.md says how to turn on TLS and the token

Exit status: 0 passed, 1 failed (with the reasons), 77 skipped (a tool is missing).
"""

import os
import re
import subprocess
import sys
from typing import Dict, List, Set

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir, os.pardir))
DEPLOY = os.path.join(ROOT, "deploy")
SKIPPED = 77


class CheckFailed(Exception):
    pass


def run(command: List[str], env=None) -> str:
    completed = subprocess.run(command, capture_output=True, text=True, env=env)
    if completed.returncode != 0:
        raise CheckFailed(f"{' '.join(command)} failed ({completed.returncode}):\n"
                          f"{completed.stderr or completed.stdout}")
    return completed.stdout


# -- Dockerfile parsing -----------------------------------------------------------------------

def dockerfile_stages(path: str) -> Dict[str, List[str]]:
    """Stage name -> its instructions (continuation lines joined, comments dropped)."""
    stages: Dict[str, List[str]] = {}
    current = None
    logical = ""
    with open(path, encoding="utf-8") as file:
        for line in file:
            stripped = line.strip()
            if not logical and (not stripped or stripped.startswith("#")):
                continue
            if stripped.startswith("#"):  # a comment inside a continued instruction
                continue
            logical += " " + stripped.rstrip("\\")
            if stripped.endswith("\\"):
                continue
            instruction, logical = logical.strip(), ""
            match = re.match(r"FROM\s+\S+(?:\s+AS\s+(\S+))?", instruction, re.IGNORECASE)
            if match:
                current = match.group(1) or f"stage{len(stages)}"
                stages[current] = []
            elif current is not None:
                stages[current].append(instruction)
    return stages


def apt_installs(instructions: List[str]) -> List[str]:
    """Package names of every `apt-get install` in these instructions."""
    packages = []
    for instruction in instructions:
        for command in re.split(r"&&|;", instruction):
            words = command.split()
            if "apt-get" in words and "install" in words:
                after = words[words.index("install") + 1:]
                packages += [w for w in after if not w.startswith("-")]
    return packages


def install_deps_packages() -> List[str]:
    """The packages=( ... ) array of deploy/install-deps.sh (the build stage runs it)."""
    with open(os.path.join(DEPLOY, "install-deps.sh"), encoding="utf-8") as file:
        text = file.read()
    match = re.search(r"^packages=\((.*?)^\)", text, re.MULTILINE | re.DOTALL)
    if not match:
        raise CheckFailed("install-deps.sh: no packages=( ... ) array")
    body = re.sub(r"#.*", "", match.group(1))
    return body.split()


def runtime_packages() -> List[str]:
    stages = dockerfile_stages(os.path.join(DEPLOY, "Dockerfile"))
    if "runtime" not in stages:
        raise CheckFailed(f"Dockerfile: no stage named 'runtime' (stages: {', '.join(stages)})")
    packages = apt_installs(stages["runtime"])
    if not packages:
        raise CheckFailed("Dockerfile: the runtime stage installs no packages")
    return packages


# -- checks -----------------------------------------------------------------------------------

def require_bookworm() -> None:
    with open("/etc/os-release", encoding="utf-8") as file:
        release = file.read()
    if "VERSION_CODENAME=bookworm" not in release:
        print("skipped: this machine is not Debian bookworm, its archive says nothing about "
              "bookworm's packages")
        sys.exit(SKIPPED)


def check_packages() -> None:
    require_bookworm()
    stages = dockerfile_stages(os.path.join(DEPLOY, "Dockerfile"))
    wanted: Dict[str, str] = {}
    for stage, instructions in stages.items():
        for package in apt_installs(instructions):
            wanted.setdefault(package, f"Dockerfile stage '{stage}'")
    if not any("install-deps.sh" in i for i in stages.get("build", [])):
        raise CheckFailed("Dockerfile: the build stage does not run deploy/install-deps.sh")
    for package in install_deps_packages():
        wanted.setdefault(package, "install-deps.sh (build stage)")
    # One apt-cache call for all packages: its output is one "name:" block per package.
    policy = run(["apt-cache", "policy", *sorted(wanted)])
    blocks = dict(re.findall(r"^(\S+?):\n((?:[ \t].*\n?)*)", policy, re.MULTILINE))
    missing = []
    for package, where in sorted(wanted.items()):
        block = blocks.get(package, "")
        candidate = re.search(r"Candidate:\s*(\S+)", block)
        if not candidate or candidate.group(1) == "(none)" or "bookworm" not in block:
            missing.append(f"{package} ({where})")
    if missing:
        raise CheckFailed("not in Debian bookworm: " + ", ".join(missing))
    print(f"all {len(wanted)} packages exist in bookworm")


def owner_packages(library_paths: List[str]) -> Dict[str, str]:
    """library path -> the Debian package that ships it, trying both sides of the /usr merge.
    One dpkg-query call for all paths (each call reads every package's file list)."""
    variants: Dict[str, List[str]] = {}
    for path in library_paths:
        names = [path, os.path.realpath(path)]
        for name in list(names):
            if name.startswith("/usr/lib/"):
                names.append(name[len("/usr"):])
            elif name.startswith("/lib/"):
                names.append("/usr" + name)
        variants[path] = names
    queried = sorted({name for names in variants.values() for name in names})
    completed = subprocess.run(["dpkg-query", "-S", *queried], capture_output=True, text=True)
    shipped_by = {}
    for line in completed.stdout.splitlines():  # "pkg:arch: /path" (or "pkg1, pkg2: /path")
        package, _, path = line.rpartition(": ")
        shipped_by[path.strip()] = package.split(",")[0].split(":")[0].strip()
    owners = {}
    for path, names in variants.items():
        owner = next((shipped_by[n] for n in names if n in shipped_by), None)
        if owner is None:
            raise CheckFailed(f"no Debian package ships {path}: built from source? It would be "
                              "missing from the runtime image")
        owners[path] = owner
    return owners


def needed_libraries(binary: str) -> List[str]:
    dynamic = run(["readelf", "-d", binary])
    return re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dynamic)


def resolved_libraries(binary: str) -> Dict[str, str]:
    """soname -> resolved path for every library the loader maps (ldd, transitively)."""
    libraries = {}
    for line in run(["ldd", binary]).splitlines():
        match = re.match(r"\s*(\S+)\s+=>\s+(/\S+)", line)
        if match:
            libraries[match.group(1)] = match.group(2)
        elif "not found" in line:
            raise CheckFailed(f"{binary}: {line.strip()}")
    return libraries


def dependency_closure(packages: List[str]) -> Set[str]:
    output = run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
                  "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances",
                  "--no-pre-depends", *packages])
    closure = set()
    for line in output.splitlines():
        name = line.strip()
        if line and not line.startswith(" ") and not name.startswith("<"):
            closure.add(name)
        match = re.match(r"\s*(?:\|)?Depends:\s*(\S+)", line)
        if match and not match.group(1).startswith("<"):
            closure.add(match.group(1))
    return {name.split(":")[0] for name in closure}


def check_libraries(binaries: List[str]) -> None:
    require_bookworm()
    listed = runtime_packages()
    closure = dependency_closure(listed)
    problems = []
    for binary in binaries:
        if not os.path.isfile(binary):
            raise CheckFailed(f"{binary}: not built")
        resolved = resolved_libraries(binary)
        needed = set(needed_libraries(binary))
        owners = owner_packages(sorted(resolved.values()))
        for soname, path in sorted(resolved.items()):
            package = owners[path]
            if soname in needed and package not in listed:
                problems.append(f"{os.path.basename(binary)} needs {soname} from {package}, "
                                "which the runtime stage does not install")
            elif package not in closure:
                problems.append(f"{os.path.basename(binary)} loads {soname} from {package}, "
                                "which no runtime package depends on")
        print(f"{binary}: {len(resolved)} libraries ({len(needed)} direct), all packaged")
    if problems:
        raise CheckFailed("\n".join(problems))


# The server's defaults (server/server_config.hpp): how long a stop takes at most.
DEFAULT_DRAIN_SECONDS = 5.0
DEFAULT_DRAIN_TIMEOUT = 20.0


def flag_value(args: List[str], name: str, default: float) -> float:
    """The value of --name=VALUE (or --name VALUE) in a container's arguments."""
    for i, arg in enumerate(args):
        if arg.startswith(f"--{name}="):
            return float(arg.split("=", 1)[1])
        if arg == f"--{name}" and i + 1 < len(args):
            return float(args[i + 1])
    return default


def longest_stop(args: List[str]) -> float:
    """Seconds from SIGTERM to exit at most: the drain period plus the shutdown timeout."""
    return (flag_value(args, "drain-seconds", DEFAULT_DRAIN_SECONDS) +
            flag_value(args, "drain-timeout", DEFAULT_DRAIN_TIMEOUT))


def compose_seconds(text) -> float:
    """A compose duration ("30s", "1m30s", or a number of seconds)."""
    if isinstance(text, (int, float)):
        return float(text)
    total = 0.0
    for amount, unit in re.findall(r"([0-9.]+)(h|m|s|ms|us)", str(text)):
        total += float(amount) * {"h": 3600, "m": 60, "s": 1, "ms": 1e-3, "us": 1e-6}[unit]
    return total


def port_mapping(port) -> tuple:
    """(host_ip, published, target) of a compose port in long or short syntax."""
    if isinstance(port, dict):
        return (port.get("host_ip", ""), str(port.get("published")), str(port.get("target")))
    parts = str(port).split("/")[0].split(":")  # [host_ip:]published:target
    host_ip = parts[0] if len(parts) == 3 else ""
    return (host_ip, parts[-2], parts[-1])


def check_dockerfile() -> None:
    stages = dockerfile_stages(os.path.join(DEPLOY, "Dockerfile"))
    with open(os.path.join(DEPLOY, "Dockerfile"), encoding="utf-8") as file:
        bases = re.findall(r"^FROM\s+(\S+)", file.read(), re.MULTILINE | re.IGNORECASE)
    problems = []
    if not all(base.startswith("debian:bookworm") for base in bases):
        problems.append(f"every stage must build on debian:bookworm, got {bases}")
    runtime = stages.get("runtime", [])
    if not any(i.startswith("COPY --from=build") for i in runtime):
        problems.append("the runtime stage must copy the binaries from the build stage")
    users = [i.split()[1] for i in runtime if i.startswith("USER ")]
    if not users or users[-1].split(":")[0] in ("root", "0"):
        problems.append("the runtime stage must run as a non-root USER")
    elif not users[-1].split(":")[0].isdigit():
        # Kubernetes' runAsNonRoot can only verify a numeric user.
        problems.append(f"the runtime USER must be numeric (uid[:gid]), got {users[-1]}")
    if any(i.startswith("VOLUME ") for i in runtime):
        problems.append("the runtime stage must declare no VOLUME (it writes nothing, so the "
                        "root file system can be read-only)")
    exposed = {p for i in runtime if i.startswith("EXPOSE ") for p in i.split()[1:]}
    if not {"50051", "9464"} <= exposed:
        problems.append(f"EXPOSE 50051 (gRPC) and 9464 (metrics), got {sorted(exposed)}")
    health = [i for i in runtime if i.startswith("HEALTHCHECK ")]
    if not health or '"frogger", "health"' not in health[0]:
        problems.append("HEALTHCHECK must run `frogger health` (the gRPC health service)")
    if any(package.endswith("-dev") for package in apt_installs(runtime)):
        problems.append("the runtime stage must not install -dev packages")
    if problems:
        raise CheckFailed("Dockerfile: " + "; ".join(problems))
    print(f"Dockerfile: {len(stages)} stages on bookworm, numeric non-root runtime user, no "
          "volumes, ports, healthcheck")


def check_compose() -> None:
    try:
        import yaml
    except ImportError:
        print("skipped: PyYAML missing (apt-get install docker-compose brings python3-yaml)")
        sys.exit(SKIPPED)
    compose = os.path.join(DEPLOY, "docker-compose.yml")
    base = ["docker-compose", "--project-directory", DEPLOY, "-f", compose]
    env = {k: v for k, v in os.environ.items() if not k.startswith("FROGGER_")}
    run(base + ["config", "--quiet"], env=env)
    default = yaml.safe_load(run(base + ["config"], env=env))
    scaled = yaml.safe_load(run(base + ["--profile", "pipeline", "config"], env={
        **env, "FROGGER_REPLICAS": "3", "FROGGER_GRPC_PORTS": "50051-50053",
        "FROGGER_METRICS_PORTS": "9464-9466", "FROGGER_CPUS": "2", "FROGGER_MEMORY": "2g"}))

    def expect(condition: bool, what: str) -> None:
        if not condition:
            raise CheckFailed(f"docker-compose.yml: {what}")

    server = default["services"]["frogger"]
    expect(default["services"]["pipeline"].get("profiles") == ["pipeline"],
           "the pipeline container must be opt-in (profile 'pipeline')")
    expect(server["healthcheck"]["test"][:3] == ["CMD", "frogger", "health"],
           "the healthcheck must ask the gRPC health service (frogger health)")
    expect(server.get("restart") == "unless-stopped", "restart policy unless-stopped")
    expect(server["deploy"]["replicas"] == 1, "one replica by default")
    limits = server["deploy"]["resources"]["limits"]
    expect("cpus" in limits and "memory" in limits, "CPU and memory limits")
    expect(server["build"]["dockerfile"] == "deploy/Dockerfile", "builds deploy/Dockerfile")
    ports = [port_mapping(p) for p in server["ports"]]
    expect({(p[1], p[2]) for p in ports} == {("50051", "50051"), ("9464", "9464")},
           f"default ports 50051 (gRPC) and 9464 (metrics), got {ports}")
    expect(all(p[0] == "127.0.0.1" for p in ports), "ports bound to loopback by default")

    scaled_server = scaled["services"]["frogger"]
    expect(scaled_server["deploy"]["replicas"] == 3, "FROGGER_REPLICAS sets the replicas")
    expect({port_mapping(p)[1] for p in scaled_server["ports"]} == {"50051-50053", "9464-9466"},
           "FROGGER_*_PORTS set the published port ranges")
    expect(float(scaled_server["deploy"]["resources"]["limits"]["cpus"]) == 2.0,
           "FROGGER_CPUS sets the CPU limit")
    pipeline = scaled["services"]["pipeline"]
    expect(pipeline["build"]["target"] == "pipeline", "the pipeline builds the pipeline stage")
    expect(pipeline["depends_on"]["frogger"]["condition"] == "service_healthy",
           "the pipeline waits for a healthy server")
    expect("dns:///frogger:50051" in pipeline["command"],
           "the pipeline balances over every replica (dns:///frogger:50051)")

    for name, service in default["services"].items():
        user = str(service.get("user", "")).split(":")[0]
        expect(user.isdigit() and user != "0", f"{name}: must run as a numeric non-root user")
        expect(service.get("read_only") is True, f"{name}: read_only: true (read-only root)")
        expect(service.get("cap_drop") == ["ALL"], f"{name}: cap_drop: [ALL]")
        expect("no-new-privileges:true" in service.get("security_opt", []),
               f"{name}: security_opt no-new-privileges:true")
        expect("FROGGER_AUTH_TOKEN" in service.get("environment", {}),
               f"{name}: the token comes from FROGGER_AUTH_TOKEN")
    expect(any(str(t).startswith("/tmp") for t in server.get("tmpfs", [])),
           "the server gets a tmpfs /tmp (its root file system is read-only)")
    expect(compose_seconds(server.get("stop_grace_period", "10s")) >
           longest_stop(server.get("command", [])),
           "stop_grace_period must exceed --drain-seconds + --drain-timeout")
    with open(compose, encoding="utf-8") as file:
        text = file.read()
    expect("--tls-cert" in text and "--tls-key" in text, "the comments say how to turn on TLS")
    print("docker-compose.yml: valid, defaults and overrides as documented, hardened")


def check_k8s() -> None:
    try:
        import yaml
    except ImportError:
        print("skipped: PyYAML missing")
        sys.exit(SKIPPED)
    folder = os.path.join(DEPLOY, "k8s")
    documents = {}
    for name in sorted(os.listdir(folder)):
        if name.endswith(".yaml"):
            with open(os.path.join(folder, name), encoding="utf-8") as file:
                for document in yaml.safe_load_all(file):
                    documents[document["kind"]] = document

    def expect(condition: bool, what: str) -> None:
        if not condition:
            raise CheckFailed(f"deploy/k8s: {what}")

    for kind in ("Deployment", "Service", "HorizontalPodAutoscaler", "Kustomization"):
        expect(kind in documents, f"no {kind}")
    kustomized = set(documents["Kustomization"]["resources"])
    expect(kustomized == {n for n in os.listdir(folder) if n.endswith(".yaml")} -
           {"kustomization.yaml"}, "kustomization.yaml must list every manifest")
    deployment = documents["Deployment"]
    pod = deployment["spec"]["template"]
    labels = pod["metadata"]["labels"]
    expect(deployment["spec"]["selector"]["matchLabels"].items() <= labels.items(),
           "the selector matches the pod labels")
    container = pod["spec"]["containers"][0]
    ports = {p["name"]: p["containerPort"] for p in container["ports"]}
    expect(ports.get("grpc") == 50051 and "metrics" in ports, "grpc and metrics ports")
    expect(f"--address=0.0.0.0:{ports['grpc']}" in container["args"],
           "the server listens on the grpc port on every interface")
    for probe in ("readinessProbe", "livenessProbe"):
        expect(container.get(probe, {}).get("grpc", {}).get("port") == ports["grpc"],
               f"{probe} must be a native gRPC probe on the grpc port")
    resources = container.get("resources", {})
    for part in ("requests", "limits"):
        expect({"cpu", "memory"} <= set(resources.get(part, {})), f"resources.{part}")
    expect(pod["spec"]["securityContext"].get("runAsNonRoot") is True, "runs as non-root")
    expect(pod["spec"].get("automountServiceAccountToken") is False,
           "automountServiceAccountToken: false (the server never calls the Kubernetes API)")
    hardening = container.get("securityContext", {})
    expect(hardening.get("runAsNonRoot") is True, "the container runs as non-root")
    expect(hardening.get("readOnlyRootFilesystem") is True, "readOnlyRootFilesystem: true")
    expect(hardening.get("allowPrivilegeEscalation") is False, "allowPrivilegeEscalation: false")
    expect(hardening.get("capabilities", {}).get("drop") == ["ALL"], "capabilities drop ALL")
    token = [e for e in container.get("env", []) if e.get("name") == "FROGGER_AUTH_TOKEN"]
    expect(len(token) == 1 and "secretKeyRef" in token[0].get("valueFrom", {}),
           "FROGGER_AUTH_TOKEN must come from a Secret (valueFrom.secretKeyRef)")
    expect(not any("--auth-token" in arg for arg in container["args"]),
           "no token on the command line (visible in the pod spec and ps)")
    expect(container["readinessProbe"]["grpc"].get("service") == "frogger.v1.GraspService",
           "readiness asks the frogger.v1.GraspService health (NOT_SERVING when overloaded)")
    expect(pod["spec"].get("terminationGracePeriodSeconds", 30) > longest_stop(container["args"]),
           "terminationGracePeriodSeconds must exceed --drain-seconds + --drain-timeout")
    expect("NetworkPolicy" in documents, "no NetworkPolicy")
    policy = documents["NetworkPolicy"]["spec"]
    expect(policy["podSelector"].get("matchLabels", {}).items() <= labels.items(),
           "the NetworkPolicy selects the frogger pods")
    expect("Ingress" in policy.get("policyTypes", []) and policy.get("ingress"),
           "the NetworkPolicy restricts ingress")
    allowed = {p["port"] for rule in policy["ingress"] for p in rule.get("ports", [])}
    expect(allowed <= {ports["grpc"], ports["metrics"]},
           f"the NetworkPolicy admits only the grpc and metrics ports, got {sorted(allowed)}")

    service = documents["Service"]
    expect(service["metadata"]["name"] == "frogger-headless", "Service named frogger-headless")
    expect(service["spec"].get("clusterIP") == "None", "the Service must be headless")
    expect(service["spec"]["selector"].items() <= labels.items(), "Service selects the pods")
    expect(any(p["port"] == 50051 for p in service["spec"]["ports"]), "Service port 50051")

    hpa = documents["HorizontalPodAutoscaler"]
    target = hpa["spec"]["scaleTargetRef"]
    expect((target["kind"], target["name"]) == ("Deployment", deployment["metadata"]["name"]),
           "the HPA scales the Deployment")
    metrics = hpa["spec"]["metrics"]
    expect(any(m["type"] == "Resource" and m["resource"]["name"] == "cpu" for m in metrics),
           "the HPA scales on CPU")
    expect(1 <= hpa["spec"]["minReplicas"] <= hpa["spec"]["maxReplicas"], "replica bounds")
    with open(os.path.join(folder, "README.md"), encoding="utf-8") as file:
        readme = file.read()
    expect("dns:///frogger-headless:50051" in readme, "README names the client target")
    expect("--tls-cert" in readme and "kubectl create secret tls" in readme,
           "README says how to turn on TLS")
    expect("kubectl create secret generic frogger-auth" in readme,
           "README says how to create the token Secret")
    print(f"deploy/k8s: {len(documents)} manifests consistent")


def main(argv: List[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    try:
        if argv[0] == "compose":
            check_compose()
        elif argv[0] == "packages":
            check_packages()
        elif argv[0] == "dockerfile":
            check_dockerfile()
        elif argv[0] == "libraries":
            check_libraries(argv[1:])
        elif argv[0] == "k8s":
            check_k8s()
        else:
            print(f"unknown check '{argv[0]}'")
            return 2
    except CheckFailed as failure:
        print(f"FAILED: {failure}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
