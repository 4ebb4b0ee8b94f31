"""Soak and fault benchmark of frogger-server (issue 12): a bounded run on loopback.

Starts frogger-server (built-ins preloaded) on 127.0.0.1 and, for --duration seconds, lets
--clients client threads mix Refine, RefineStream, Generate, Evaluate, registrations, garbage
requests (random bytes, wrong lengths, unknown ids) and cancellations (cancelled streams,
short deadlines), while client processes are started and SIGKILLed mid-stream. Then it checks
that the server still answers health and a Refine, stops it with SIGTERM and reports:

  requests answered, by method and status code (and in-band RefineStream errors by code),
  lost or duplicated results (every Refine/Evaluate result and every RefineStream answer is
  matched with its candidate index), p50/p99 latency per method, peak RSS of the server
  against --cache-mb, peak thread count, the server's exit status.

    PYTHONPATH=<build>/client/python/generated /usr/bin/python3 tests/bench/server/soak.py \\
        --server <build>/server/frogger-server --duration 600 --clients 8 --cache-mb 64

(tests/bench/server/run_soak.sh does that). Exit status 0 when no result was lost or
duplicated, no call failed INTERNAL/UNKNOWN, the server survived and exited 0; 1 otherwise.
This is a benchmark, not a test: nothing runs it from ctest.
"""

import argparse
import collections
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from typing import Dict, List

import grpc

try:
    from frogger.v1 import frogger_pb2 as pb
    from frogger.v1 import frogger_pb2_grpc as pb_grpc
except ImportError as error:  # pragma: no cover
    sys.exit("soak.py needs the generated Python stubs on PYTHONPATH "
             f"(<build>/client/python/generated): {error}")

METHODS = ("Refine", "RefineStream", "Generate", "Evaluate", "RegisterObject", "RegisterRobot",
           "Garbage", "Health")


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class Stats:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.codes: Dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
        self.in_band: collections.Counter = collections.Counter()
        self.latency: Dict[str, List[float]] = collections.defaultdict(list)
        self.lost = 0
        self.duplicated = 0
        self.results_checked = 0
        self.killed_clients = 0
        self.client_errors = 0
        self.poisoned_streams = 0
        self.problems: List[str] = []

    def record(self, method: str, code: grpc.StatusCode, seconds: float) -> None:
        with self.lock:
            self.codes[method][code.name] += 1
            if code == grpc.StatusCode.OK:
                self.latency[method].append(seconds)

    def check_indices(self, method: str, expected: int, indices: List[int]) -> None:
        unique = set(indices)
        with self.lock:
            self.results_checked += len(indices)
            self.duplicated += len(indices) - len(unique)
            self.lost += len(set(range(expected)) - unique)
            extra = unique - set(range(expected))
            if extra or len(indices) != len(unique) or len(unique) != expected:
                if len(self.problems) < 20:
                    self.problems.append(f"{method}: expected indices 0..{expected - 1}, got "
                                         f"{sorted(indices)[:10]}... ({len(indices)} answers)")


def percentile(values: List[float], fraction: float) -> float:
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(fraction * len(ordered)))]


class Soak:
    def __init__(self, args: argparse.Namespace, target: str, robot: pb.RobotInfo,
                 objects: List[str]) -> None:
        self.args = args
        self.target = target
        self.robot = robot
        self.objects = objects
        self.registered: List[str] = []
        self.stats = Stats()
        self.stop = threading.Event()
        self.options = pb.RefineOptions(max_evaluations=args.max_evaluations)

    def candidate(self, rng: random.Random) -> pb.Candidate:
        q = list(self.robot.nominal_q)
        for i in range(len(q)):
            q[i] += rng.gauss(0.0, 0.05)
        q[2] += 0.12  # base above the object's centre
        return pb.Candidate(q=pb.JointVector(values=q))

    def object_id(self, rng: random.Random) -> str:
        if self.registered and rng.random() < 0.2:
            return rng.choice(self.registered)  # may have been evicted: NOT_FOUND is fine
        return rng.choice(self.objects)

    def timed(self, method: str, call):
        start = time.monotonic()
        try:
            result = call()
            code = grpc.StatusCode.OK
        except grpc.RpcError as error:
            result, code = error, error.code()
        self.stats.record(method, code, time.monotonic() - start)
        return code, result

    # -- the operations ------------------------------------------------------------------------

    def refine(self, stub, rng: random.Random) -> None:
        count = rng.randint(1, 6)
        request = pb.RefineRequest(robot_id=self.robot.robot_id, object_id=self.object_id(rng),
                                   options=self.options,
                                   candidates=[self.candidate(rng) for _ in range(count)])
        short = rng.random() < 0.1  # a deadline that may pass: DEADLINE_EXCEEDED
        code, response = self.timed("Refine", lambda: stub.Refine(
            request, timeout=0.05 if short else 120))
        if code == grpc.StatusCode.OK:
            self.stats.check_indices("Refine", count, [r.candidate_index for r in response.results])

    def evaluate(self, stub, rng: random.Random) -> None:
        count = rng.randint(1, 8)
        request = pb.EvaluateRequest(robot_id=self.robot.robot_id, object_id=self.object_id(rng),
                                     grasps=[self.candidate(rng) for _ in range(count)])
        code, response = self.timed("Evaluate", lambda: stub.Evaluate(request, timeout=60))
        if code == grpc.StatusCode.OK:
            self.stats.check_indices("Evaluate", count,
                                     [r.candidate_index for r in response.results])

    def refine_stream(self, stub, rng: random.Random) -> None:
        count = rng.randint(1, 12)
        cancel_after = rng.randint(0, count - 1) if rng.random() < 0.15 else None
        bad = rng.randrange(count) if rng.random() < 0.2 else None  # a wrong-length candidate
        # A finite but absurd base rotation (issue 12, observation 3): must fail alone.
        poisoned = rng.randrange(count) if rng.random() < 0.1 else None
        setup = pb.RefineStreamRequest(setup=pb.RefineSetup(
            robot_id=self.robot.robot_id, object_id=self.object_id(rng), options=self.options))

        def requests():
            yield setup
            for i in range(count):
                if i == bad:
                    yield pb.RefineStreamRequest(candidate=pb.Candidate(q=pb.JointVector(values=[0.0])))
                elif i == poisoned:
                    candidate = self.candidate(rng)
                    candidate.q.values[3] = 1e200
                    yield pb.RefineStreamRequest(candidate=candidate)
                else:
                    yield pb.RefineStreamRequest(candidate=self.candidate(rng))

        start = time.monotonic()
        call = stub.RefineStream(requests(), timeout=300)
        indices: List[int] = []
        cancelled = False
        try:
            for answer in call:
                indices.append(answer.candidate_index)
                if answer.HasField("error"):
                    with self.stats.lock:
                        self.stats.in_band[code_name(answer.error.code)] += 1
                        if "skipped" in answer.error.message:
                            self.stats.in_band["(of which 'skipped: ...')"] += 1
                if cancel_after is not None and len(indices) > cancel_after:
                    call.cancel()
                    cancelled = True
                    break
            code = grpc.StatusCode.OK
        except grpc.RpcError as error:
            code = error.code()
        if cancelled:
            code = grpc.StatusCode.CANCELLED
        self.stats.record("RefineStream", code, time.monotonic() - start)
        if code == grpc.StatusCode.OK:
            self.stats.check_indices("RefineStream", count, indices)
            if poisoned is not None:
                with self.stats.lock:
                    self.stats.poisoned_streams += 1

    def generate(self, stub, rng: random.Random) -> None:
        wanted = rng.randint(1, 2)
        request = pb.GenerateRequest(robot_id=self.robot.robot_id, object_id=self.object_id(rng),
                                     options=self.options, num_grasps=wanted,
                                     time_limit=rng.uniform(0.5, 3.0))
        start = time.monotonic()
        indices: List[int] = []
        try:
            for answer in stub.Generate(request, timeout=60):
                indices.append(answer.result.candidate_index)
            code = grpc.StatusCode.OK
        except grpc.RpcError as error:
            code = error.code()
        self.stats.record("Generate", code, time.monotonic() - start)
        if code == grpc.StatusCode.OK:
            with self.stats.lock:
                self.stats.results_checked += len(indices)
                self.stats.duplicated += len(indices) - len(set(indices))
                if len(indices) > wanted:
                    self.stats.problems.append(f"Generate: {len(indices)} grasps for {wanted}")

    def register(self, stub, rng: random.Random) -> None:
        if rng.random() < 0.1:
            request = pb.RegisterRobotRequest(urdf=self.args.urdf_text,
                                              hand_spec=self.args.hand_spec_text)
            self.timed("RegisterRobot", lambda: stub.RegisterRobot(request, timeout=120))
            return
        if rng.random() < 0.5:
            request = pb.RegisterObjectRequest(primitive=pb.Primitive(
                sphere=pb.Primitive.Sphere(radius=round(rng.uniform(0.02, 0.08), 4))))
        else:  # a random box as OBJ text, subdivided to give it some size
            sx, sy, sz = (rng.uniform(0.02, 0.08) for _ in range(3))
            request = pb.RegisterObjectRequest(mesh=pb.MeshSource(
                data=box_obj(sx, sy, sz, rng.randint(4, 24)).encode(), format="obj"))
        code, response = self.timed("RegisterObject",
                                    lambda: stub.RegisterObject(request, timeout=120))
        if code == grpc.StatusCode.OK:
            with self.stats.lock:
                self.registered.append(response.object_id)
                del self.registered[:-50]

    def garbage(self, channel, stub, rng: random.Random) -> None:
        kind = rng.random()
        if kind < 0.5:  # random bytes to a random method
            method = rng.choice(["RegisterObject", "RegisterRobot", "Refine", "Evaluate",
                                 "GetRobot", "ListModels"])
            call = channel.unary_unary(f"/frogger.v1.GraspService/{method}",
                                       request_serializer=None, response_deserializer=None)
            payload = bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 4096)))
            self.timed("Garbage", lambda: call(payload, timeout=30))
        elif kind < 0.75:  # wrong lengths, NaN
            q = [float("nan")] * rng.randint(0, 40)
            request = pb.RefineRequest(robot_id=self.robot.robot_id, object_id=self.objects[0],
                                       candidates=[pb.Candidate(q=pb.JointVector(values=q))])
            self.timed("Garbage", lambda: stub.Refine(request, timeout=30))
        else:  # unknown ids, a mesh that is not one
            if rng.random() < 0.5:
                request = pb.RefineRequest(robot_id="sha256:" + "0" * 64, object_id="nope",
                                           candidates=[self.candidate(rng)])
                self.timed("Garbage", lambda: stub.Refine(request, timeout=30))
            else:
                request = pb.RegisterObjectRequest(mesh=pb.MeshSource(
                    data=bytes(rng.getrandbits(8) for _ in range(512)),
                    format=rng.choice(["obj", "stl", "ply", "off", "gltf", ""])))
                self.timed("Garbage", lambda: stub.RegisterObject(request, timeout=30))

    # -- the load ------------------------------------------------------------------------------

    def client_loop(self, seed: int) -> None:
        rng = random.Random(seed)
        channel = grpc.insecure_channel(self.target, options=[
            ("grpc.max_send_message_length", 64 << 20), ("grpc.max_receive_message_length", 64 << 20)])
        stub = pb_grpc.GraspServiceStub(channel)
        operations = [(self.refine, 30), (self.refine_stream, 25), (self.evaluate, 15),
                      (self.generate, 8), (self.register, 7), (self.garbage, 15)]
        total = sum(weight for _, weight in operations)
        while not self.stop.is_set():
            pick = rng.uniform(0, total)
            for operation, weight in operations:
                pick -= weight
                if pick <= 0:
                    break
            try:
                if operation == self.garbage:
                    operation(channel, stub, rng)
                else:
                    operation(stub, rng)
            except Exception as error:  # a bug of the soak itself: report, keep going
                with self.stats.lock:
                    self.stats.client_errors += 1
                    if len(self.stats.problems) < 20:
                        self.stats.problems.append(f"client error: {error!r}")
        channel.close()

    def killer_loop(self, seed: int) -> None:
        """Starts a client process that streams candidates and SIGKILLs it mid-stream."""
        rng = random.Random(seed)
        while not self.stop.is_set():
            child = subprocess.Popen(
                [sys.executable, __file__, "--child", self.target, self.robot.robot_id,
                 rng.choice(self.objects), str(self.args.max_evaluations)],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            self.stop.wait(rng.uniform(0.5, 3.0))
            child.send_signal(signal.SIGKILL)
            child.wait()
            with self.stats.lock:
                self.stats.killed_clients += 1
            self.stop.wait(rng.uniform(0.5, self.args.kill_every))


def code_name(number: int) -> str:
    for code in grpc.StatusCode:
        if code.value[0] == number:
            return code.name
    return str(number)


def box_obj(sx: float, sy: float, sz: float, n: int) -> str:
    """An axis-aligned box as OBJ, each face split into n × n quads (two triangles each)."""
    lines, index = [], 1
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u_axis, v_axis = [a for a in range(3) if a != axis]
            half = (sx / 2, sy / 2, sz / 2)
            base = index
            for i in range(n + 1):
                for j in range(n + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = sign * half[axis]
                    p[u_axis] = -half[u_axis] + 2 * half[u_axis] * i / n
                    p[v_axis] = -half[v_axis] + 2 * half[v_axis] * j / n
                    lines.append(f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}")
                    index += 1
            for i in range(n):
                for j in range(n):
                    a, b = base + i * (n + 1) + j, base + (i + 1) * (n + 1) + j
                    c, d = b + 1, a + 1
                    # Outward winding: flip for the faces whose (u, v, axis) basis is left-handed.
                    flip = (sign < 0) != (axis == 1)
                    lines.append(f"f {a} {d} {c}" if flip else f"f {a} {b} {c}")
                    lines.append(f"f {a} {c} {b}" if flip else f"f {a} {c} {d}")
    return "\n".join(lines) + "\n"


def child_main(target: str, robot_id: str, object_id: str, max_evaluations: int) -> int:
    """A client process: one RefineStream with many candidates; never ends on its own."""
    channel = grpc.insecure_channel(target)
    stub = pb_grpc.GraspServiceStub(channel)
    robot = stub.GetRobot(pb.GetRobotRequest(robot_id=robot_id), timeout=30)
    rng = random.Random(os.getpid())

    def requests():
        yield pb.RefineStreamRequest(setup=pb.RefineSetup(
            robot_id=robot_id, object_id=object_id,
            options=pb.RefineOptions(max_evaluations=max_evaluations)))
        while True:
            q = [v + rng.gauss(0.0, 0.05) for v in robot.nominal_q]
            q[2] += 0.12
            yield pb.RefineStreamRequest(candidate=pb.Candidate(q=pb.JointVector(values=q)))
            time.sleep(0.01)

    for _ in stub.RefineStream(requests()):
        pass
    return 0


def read_proc(pid: int) -> Dict[str, int]:
    values = {}
    with open(f"/proc/{pid}/status", encoding="ascii") as status:
        for line in status:
            key, _, rest = line.partition(":")
            if key in ("VmRSS", "Threads"):
                values[key] = int(rest.split()[0])
    return values


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        return child_main(sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5]))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--server", required=True, help="the frogger-server executable")
    parser.add_argument("--assets", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                         "..", "assets"))
    parser.add_argument("--duration", type=float, default=60.0, help="seconds of load")
    parser.add_argument("--clients", type=int, default=8, help="client threads")
    parser.add_argument("--killers", type=int, default=1,
                        help="loops starting and SIGKILLing client processes")
    parser.add_argument("--kill-every", type=float, default=4.0,
                        help="most seconds between two killed clients of one loop")
    parser.add_argument("--threads", type=int, default=2, help="the server's --threads")
    parser.add_argument("--cache-mb", type=int, default=64, help="the server's --cache-mb")
    parser.add_argument("--queue-limit", type=int, default=64, help="the server's --queue-limit")
    parser.add_argument("--max-evaluations", type=int, default=300,
                        help="NLopt maxeval of every refine (bounds a solve)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json", help="also write the figures to this file")
    args = parser.parse_args()
    with open(os.path.join(args.assets, "robots/allegro_rh/allegro_rh.urdf"), "rb") as file:
        args.urdf_text = file.read()
    with open(os.path.join(args.assets, "robots/allegro_rh/allegro_rh.hand.json"), "rb") as file:
        args.hand_spec_text = file.read()

    metrics_port = free_port()
    # The server log goes to the temporary directory, not into the caller's working tree.
    log_path = os.path.join(tempfile.gettempdir(), f"frogger-soak-server-{os.getpid()}.log")
    log = open(log_path, "wb")
    server = subprocess.Popen(
        [args.server, "--address", "127.0.0.1:0", "--metrics-address",
         f"127.0.0.1:{metrics_port}", "--threads", str(args.threads), "--cache-mb",
         str(args.cache_mb), "--queue-limit", str(args.queue_limit), "--log-level", "warn",
         "--drain-seconds", "1", "--drain-timeout", "20"],
        stdout=subprocess.PIPE, stderr=log)
    try:
        return run_soak(args, server, metrics_port, log_path)
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()


def run_soak(args: argparse.Namespace, server: subprocess.Popen, metrics_port: int,
             log_path: str) -> int:
    line = server.stdout.readline().decode()
    if "listening on " not in line:
        print(f"the server did not start: {line!r} (log: {log_path})")
        return 1
    target = line.split("listening on ", 1)[1].strip()
    channel = grpc.insecure_channel(target)
    stub = pb_grpc.GraspServiceStub(channel)
    robot = stub.GetRobot(pb.GetRobotRequest(robot_id="allegro_rh"), timeout=30)
    listing = stub.ListModels(pb.ListModelsRequest(), timeout=30)
    objects = [o.object_id for o in listing.objects if o.builtin][:4]
    baseline = read_proc(server.pid)

    soak = Soak(args, target, robot, objects)
    peaks = {"VmRSS": baseline["VmRSS"], "Threads": baseline["Threads"]}
    # What the server charges to --cache-mb (frogger_cache_bytes): its peak, and the RSS at
    # that moment, to tell charged memory from the rest (gRPC buffers, allocator, built-ins).
    charged = {"peak": 0.0, "pinned": 0.0, "rss_kb_at_peak": 0}

    def scrape_cache_bytes() -> Dict[str, float]:
        values = {}
        with urllib.request.urlopen(f"http://127.0.0.1:{metrics_port}/metrics", timeout=5) as page:
            for line in page.read().decode().splitlines():
                if line.startswith("frogger_cache_bytes{"):
                    values[line.split('"')[1]] = float(line.rsplit(" ", 1)[1])
        return values

    def sample() -> None:
        ticks = 0
        while not soak.stop.wait(0.5):
            try:
                now = read_proc(server.pid)
            except OSError:
                return
            for key in peaks:
                peaks[key] = max(peaks[key], now[key])
            ticks += 1
            if ticks % 2 == 0:
                try:
                    values = scrape_cache_bytes()
                except OSError:
                    continue
                if values.get("false", 0.0) > charged["peak"]:
                    charged["peak"] = values["false"]
                    charged["rss_kb_at_peak"] = now["VmRSS"]
                charged["pinned"] = values.get("true", charged["pinned"])

    threads = [threading.Thread(target=soak.client_loop, args=(args.seed * 1000 + i,))
               for i in range(args.clients)]
    threads += [threading.Thread(target=soak.killer_loop, args=(args.seed * 2000 + i,))
                for i in range(args.killers)]
    threads.append(threading.Thread(target=sample))
    started = time.monotonic()
    print(f"soak: {args.clients} clients + {args.killers} killer loop(s) for {args.duration:.0f} s "
          f"against {target} (--threads {args.threads}, --cache-mb {args.cache_mb}, "
          f"--queue-limit {args.queue_limit}); server log {log_path}", flush=True)
    for thread in threads:
        thread.start()
    soak.stop.wait(args.duration)
    soak.stop.set()
    for thread in threads:
        thread.join()
    elapsed = time.monotonic() - started

    # The server must still be fine: health, one Refine, a clean SIGTERM.
    alive = server.poll() is None
    final_health = final_refine = "not asked"
    try:
        health = channel.unary_unary("/grpc.health.v1.Health/Check",
                                     request_serializer=None, response_deserializer=None)
        answer = health(b"", timeout=10)
        final_health = "SERVING" if answer == b"\x08\x01" else f"answer {answer!r}"
    except grpc.RpcError as error:
        final_health = error.code().name
    except Exception:  # noqa: BLE001
        final_health = "error"
    try:
        response = stub.Refine(pb.RefineRequest(
            robot_id=robot.robot_id, object_id=objects[0], options=soak.options,
            candidates=[soak.candidate(random.Random(0))]), timeout=60)
        final_refine = f"OK ({len(response.results)} result)"
    except grpc.RpcError as error:
        final_refine = error.code().name
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{metrics_port}/metrics", timeout=10) as page:
            metrics_text = page.read().decode()
    except OSError:
        metrics_text = ""
    try:
        rss_after_kb = read_proc(server.pid)["VmRSS"]
    except OSError:
        rss_after_kb = 0
    server.send_signal(signal.SIGTERM)
    try:
        exit_code = server.wait(timeout=60)
    except subprocess.TimeoutExpired:
        server.kill()
        exit_code = "killed after 60 s"
    channel.close()

    stats = soak.stats
    answered = sum(sum(c.values()) for c in stats.codes.values())
    report = {
        "duration_s": round(elapsed, 1), "clients": args.clients, "killed_clients": stats.killed_clients,
        "server_threads": args.threads, "cache_mb": args.cache_mb,
        "requests_answered": answered,
        "codes": {m: dict(c) for m, c in sorted(stats.codes.items())},
        "stream_in_band_errors": dict(stats.in_band),
        "results_checked": stats.results_checked, "lost": stats.lost,
        "duplicated": stats.duplicated, "problems": stats.problems,
        "soak_client_errors": stats.client_errors,
        "poisoned_streams_completed": stats.poisoned_streams,
        "latency_s": {m: {"n": len(v), "p50": round(percentile(v, 0.5), 4),
                          "p99": round(percentile(v, 0.99), 4)}
                      for m, v in sorted(stats.latency.items())},
        "rss_mb": {"start": round(baseline["VmRSS"] / 1024, 1),
                   "peak": round(peaks["VmRSS"] / 1024, 1),
                   "after": round(rss_after_kb / 1024, 1)},
        "charged_to_cache_mb": {"peak_mb": round(charged["peak"] / 2**20, 1),
                                "rss_mb_at_that_peak": round(charged["rss_kb_at_peak"] / 1024, 1),
                                "pinned_builtins_mb": round(charged["pinned"] / 2**20, 1)},
        "threads": {"start": baseline["Threads"], "peak": peaks["Threads"]},
        "server_alive_after": alive, "final_health": final_health, "final_refine": final_refine,
        "server_exit": exit_code,
        "server_metrics_requests": [l for l in metrics_text.splitlines()
                                    if l.startswith("frogger_requests_total")],
    }
    print(json.dumps({k: v for k, v in report.items() if k != "server_metrics_requests"},
                     indent=1))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as file:
            json.dump(report, file, indent=1)
    failed_internal = sum(c.get("INTERNAL", 0) + c.get("UNKNOWN", 0) for c in stats.codes.values())
    ok = (stats.lost == 0 and stats.duplicated == 0 and alive and exit_code == 0 and
          failed_internal == 0 and final_health == "SERVING" and not stats.problems)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
