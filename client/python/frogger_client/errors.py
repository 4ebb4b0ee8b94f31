"""Errors of the frogger client: every failed RPC becomes a FroggerError."""

from typing import Optional

import grpc

_CODES_BY_NUMBER = {code.value[0]: code for code in grpc.StatusCode}


def status_code_from_number(number: int) -> grpc.StatusCode:
    """The grpc.StatusCode of a numeric google.rpc.Code (UNKNOWN for numbers gRPC lacks)."""
    return _CODES_BY_NUMBER.get(number, grpc.StatusCode.UNKNOWN)


class FroggerError(Exception):
    """A call the server (or the channel) refused.

    Attributes:
        code: the gRPC status, e.g. grpc.StatusCode.INVALID_ARGUMENT for bad input, NOT_FOUND for
            an id the server has not cached, UNAVAILABLE when no server could be reached.
        details: the server's message; for INVALID_ARGUMENT it names the offending field, e.g.
            "candidates[3].q: expected 22 values, got 21".
    """

    def __init__(self, code: grpc.StatusCode, details: str):
        super().__init__(f"{code.name}: {details}")
        self.code = code
        self.details = details

    @classmethod
    def from_rpc_error(cls, error: grpc.RpcError) -> "FroggerError":
        """Wraps a grpc.RpcError raised by a stub call (it is also a grpc.Call)."""
        code: Optional[grpc.StatusCode] = error.code() if hasattr(error, "code") else None
        details: Optional[str] = error.details() if hasattr(error, "details") else None
        return cls(code or grpc.StatusCode.UNKNOWN, details or str(error))
