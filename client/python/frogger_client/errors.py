"""Errors of the frogger client: every failed RPC becomes a FroggerError."""

from typing import Iterator, List, NamedTuple, Optional, Tuple

import grpc

_CODES_BY_NUMBER = {code.value[0]: code for code in grpc.StatusCode}

# The trailer in which gRPC servers send a serialized google.rpc.Status.
STATUS_DETAILS_KEY = "grpc-status-details-bin"
_BAD_REQUEST_TYPE = "type.googleapis.com/google.rpc.BadRequest"
_RETRY_INFO_TYPE = "type.googleapis.com/google.rpc.RetryInfo"


def status_code_from_number(number: int) -> grpc.StatusCode:
    """The grpc.StatusCode of a numeric google.rpc.Code (UNKNOWN for numbers gRPC lacks)."""
    return _CODES_BY_NUMBER.get(number, grpc.StatusCode.UNKNOWN)


class FieldViolation(NamedTuple):
    """One request field the server named as invalid (google.rpc.BadRequest.FieldViolation)."""

    field: str  # e.g. "candidates[3].q"
    description: str  # e.g. "expected 22 values, got 21"


# -- A minimal protobuf wire reader for google.rpc.Status and its two detail messages. -------
# (The client depends on grpcio and protobuf only; googleapis-common-protos is not in Debian.)


def _varint(data: bytes, at: int) -> Tuple[int, int]:
    value, shift = 0, 0
    while True:
        if at >= len(data) or shift > 63:
            raise ValueError("truncated varint")
        byte = data[at]
        at += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return value, at


def _fields(data: bytes) -> Iterator[Tuple[int, object]]:
    """(field number, value) of each field: an int for varints, bytes for length-delimited."""
    at = 0
    while at < len(data):
        key, at = _varint(data, at)
        number, wire_type = key >> 3, key & 7
        if wire_type == 0:
            value, at = _varint(data, at)
            yield number, value
        elif wire_type == 2:
            length, at = _varint(data, at)
            if at + length > len(data):
                raise ValueError("truncated field")
            yield number, data[at:at + length]
            at += length
        elif wire_type == 1:
            at += 8
        elif wire_type == 5:
            at += 4
        else:
            raise ValueError(f"unsupported wire type {wire_type}")


def parse_status_details(blob: bytes) -> Tuple[List[FieldViolation], Optional[float]]:
    """Field violations and the retry delay (s) of a serialized google.rpc.Status.

    Unknown detail types are skipped; malformed bytes give ([], None).
    """
    violations: List[FieldViolation] = []
    retry_delay: Optional[float] = None
    try:
        for number, detail in _fields(blob):
            if number != 3 or not isinstance(detail, bytes):  # Status.details (Any)
                continue
            parts = dict(_fields(detail))  # Any: type_url = 1, value = 2
            type_url, value = parts.get(1, b""), parts.get(2, b"")
            if type_url == _BAD_REQUEST_TYPE.encode():
                for field_number, violation in _fields(value):
                    if field_number == 1 and isinstance(violation, bytes):
                        entry = dict(_fields(violation))
                        violations.append(FieldViolation(
                            bytes(entry.get(1, b"")).decode("utf-8", "replace"),
                            bytes(entry.get(2, b"")).decode("utf-8", "replace")))
            elif type_url == _RETRY_INFO_TYPE.encode():
                duration = dict(_fields(dict(_fields(value)).get(1, b"")))
                seconds, nanos = int(duration.get(1, 0)), int(duration.get(2, 0))
                retry_delay = seconds + nanos * 1e-9
    except (ValueError, TypeError):
        return [], None
    return violations, retry_delay


class FroggerError(Exception):
    """A call the server (or the channel) refused.

    Attributes:
        code: the gRPC status, e.g. grpc.StatusCode.INVALID_ARGUMENT for bad input, NOT_FOUND for
            an id the server has not cached, UNAVAILABLE when no server could be reached.
        details: the server's message; for INVALID_ARGUMENT it names the offending field, e.g.
            "candidates[3].q: expected 22 values, got 21".
        field_violations: the same structurally (google.rpc.BadRequest in the status details),
            e.g. [FieldViolation("candidates[3].q", "expected 22 values, got 21")]; empty when
            the server sent none.
        retry_delay: seconds the server asks to wait before retrying (google.rpc.RetryInfo,
            sent with RESOURCE_EXHAUSTED), or None.
    """

    def __init__(self, code: grpc.StatusCode, details: str,
                 field_violations: Optional[List[FieldViolation]] = None,
                 retry_delay: Optional[float] = None):
        super().__init__(f"{code.name}: {details}")
        self.code = code
        self.details = details
        self.field_violations = list(field_violations or [])
        self.retry_delay = retry_delay

    @classmethod
    def from_rpc_error(cls, error: grpc.RpcError) -> "FroggerError":
        """Wraps a grpc.RpcError raised by a stub call (it is also a grpc.Call)."""
        code: Optional[grpc.StatusCode] = error.code() if hasattr(error, "code") else None
        details: Optional[str] = error.details() if hasattr(error, "details") else None
        violations: List[FieldViolation] = []
        retry_delay: Optional[float] = None
        trailing = error.trailing_metadata() if hasattr(error, "trailing_metadata") else None
        for key, value in trailing or ():
            if key == STATUS_DETAILS_KEY and isinstance(value, bytes):
                violations, retry_delay = parse_status_details(value)
        return cls(code or grpc.StatusCode.UNKNOWN, details or str(error), violations, retry_delay)


class BatchError(FroggerError):
    """A batch call that stopped before every candidate was answered.

    Attributes (besides FroggerError's):
        partial: a RefineResults of the candidates that were answered (``partial.indices`` says
            which), never lost because another chunk failed.
        missing: the indices in the batch of the candidates without a result.
    """

    def __init__(self, error: FroggerError, partial, missing):
        super().__init__(error.code, error.details, error.field_violations, error.retry_delay)
        self.partial = partial
        self.missing = list(missing)


def unreachable(error: "FroggerError", target: str) -> "FroggerError":
    """UNAVAILABLE rephrased to name the target that could not be reached."""
    if error.code != grpc.StatusCode.UNAVAILABLE or "frogger server" in error.details:
        return error
    return FroggerError(error.code, f"no frogger server reachable at {target} ({error.details})",
                        error.field_violations, error.retry_delay)
