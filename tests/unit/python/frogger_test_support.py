"""Shared pieces of the Python client tests: a frogger-server child process on loopback (whose
clean exit after SIGTERM every test checks), what the build has (MuJoCo), and a runner whose
exit status tells ctest that everything was skipped (77; the test command's skip guard then
fails unless the skip is a documented one)."""

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import unittest
import urllib.request
from typing import List, Optional

SKIPPED_EXIT_CODE = 77  # ctest SKIP_RETURN_CODE


def free_port() -> int:
    """A TCP port that was free a moment ago (for the metrics listener, which has no port 0
    report)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class ServerProcess:
    """frogger-server on 127.0.0.1 with a free port; stop() sends SIGTERM, kill() SIGKILL."""

    def __init__(self, threads: int = 2, metrics: bool = False, extra_args: List[str] = ()):
        binary = os.environ.get("FROGGER_SERVER")
        if not binary or not os.path.isfile(binary):  # CMake always sets it: a failure
            raise RuntimeError(f"FROGGER_SERVER '{binary}' is not a built frogger-server")
        self.metrics_port: Optional[int] = free_port() if metrics else None
        metrics_address = f"127.0.0.1:{self.metrics_port}" if metrics else "off"
        # No drain period at teardown (its 5 s default suits Kubernetes, not a test suite)
        # unless a test asks for one.
        drain = [] if "--drain-seconds" in extra_args else ["--drain-seconds", "0"]
        self.process = subprocess.Popen(
            [binary, "--address", "127.0.0.1:0", "--threads", str(threads),
             "--metrics-address", metrics_address, "--log-level", "warn", *drain, *extra_args],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.port = self._read_port(timeout=30.0)
        self.address = f"127.0.0.1:{self.port}"
        # Keep draining the pipes so that a chatty server never blocks on a full pipe.
        self.stderr_lines: List[str] = []
        for stream, sink in ((self.process.stdout, []), (self.process.stderr, self.stderr_lines)):
            threading.Thread(target=self._drain, args=(stream, sink), daemon=True).start()

    def _read_port(self, timeout: float) -> int:
        deadline = time.monotonic() + timeout
        pattern = re.compile(r"listening on .*:(\d+)\s*$")
        while time.monotonic() < deadline:
            line = self.process.stdout.readline()
            if not line:
                break
            match = pattern.search(line)
            if match:
                return int(match.group(1))
        self.process.kill()
        raise RuntimeError(f"frogger-server did not start: {self.process.stderr.read()}")

    @staticmethod
    def _drain(stream, sink: List[str]) -> None:
        for line in stream:
            sink.append(line)

    def metrics_text(self) -> str:
        """The Prometheus text of GET /metrics."""
        url = f"http://127.0.0.1:{self.metrics_port}/metrics"
        with urllib.request.urlopen(url, timeout=5) as response:
            return response.read().decode()

    def refined_candidates(self) -> int:
        """Candidates this server has refined (frogger_candidate_duration_seconds count)."""
        match = re.search(r'^frogger_candidate_duration_seconds_count\{kind="refine"\}\s+(\S+)',
                          self.metrics_text(), re.MULTILINE)
        return int(float(match.group(1))) if match else 0

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=10)

    def stop(self) -> int:
        """SIGTERM, then the exit status (SIGKILL after 20 s: then -9)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode

    def stop_cleanly(self) -> None:
        """stop(), and AssertionError unless the server exited 0 (a crash or a hang on
        shutdown is a bug), with the end of its stderr."""
        code = self.stop()
        if code != 0:
            tail = "".join(self.stderr_lines[-20:])
            raise AssertionError(f"frogger-server exited with {code} after SIGTERM:\n{tail}")


def build_has_mujoco() -> bool:
    """FROGGER_WITH_SIM from CMake: 1 when the server is built with the MuJoCo physics check."""
    value = os.environ.get("FROGGER_WITH_SIM")
    if value not in ("0", "1"):
        raise RuntimeError(f"FROGGER_WITH_SIM is '{value}', expected 0 or 1 (set by CMake)")
    return value == "1"


def main() -> int:
    """Runs the calling module's tests; 77 when every test was skipped, 1 on a failure."""
    program = unittest.main(module="__main__", exit=False, verbosity=2)
    result = program.result
    if not result.wasSuccessful():
        return 1
    if result.testsRun and len(result.skipped) == result.testsRun:
        return SKIPPED_EXIT_CODE
    return 0
