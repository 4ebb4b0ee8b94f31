"""Every replica a target names, for registering a model on each of them.

A round-robin channel picks a replica per call, so a registration sent through it after a
NOT_FOUND lands on *some* replica, not necessarily the one that lacked the model (with
sequential calls over three replicas, the retry then hits a third, and one replica may never
get the model). The client therefore registers again on every address the target resolves to,
each through its own single-address (pick_first) channel, and tolerates replicas that are down.
"""

import socket
from typing import List, Optional, Tuple

#: Schemes whose addresses gRPC takes literally (a comma-separated list after the scheme).
_LITERAL_SCHEMES = ("ipv4:", "ipv6:")


def _split_host_port(authority: str) -> Optional[Tuple[str, str]]:
    """("host", "port") of "host:port" or "[v6]:port"; None without a port."""
    if authority.startswith("["):
        host, bracket, rest = authority[1:].partition("]")
        if not bracket or not rest.startswith(":") or not rest[1:].isdigit():
            return None
        return host, rest[1:]
    host, colon, port = authority.rpartition(":")
    if not colon or not host or not port.isdigit() or ":" in host:
        return None
    return host, port


def _join(host: str, port: str) -> str:
    return f"[{host}]:{port}" if ":" in host else f"{host}:{port}"


def _resolve(authority: str) -> Optional[List[str]]:
    """Every address of "host:port" (getaddrinfo, in its order, each once); None when it names
    no port or does not resolve (the caller then registers through the balanced channel)."""
    parts = _split_host_port(authority)
    if parts is None:
        return None
    host, port = parts
    try:
        infos = socket.getaddrinfo(host, int(port), type=socket.SOCK_STREAM)
    except (socket.gaierror, UnicodeError, OSError):
        return None
    addresses: List[str] = []
    for family, _, _, _, sockaddr in infos:
        if family not in (socket.AF_INET, socket.AF_INET6):
            continue
        address = _join(sockaddr[0], port)
        if address not in addresses:
            addresses.append(address)
    return addresses or None


def replica_addresses(target: str) -> Optional[List[str]]:
    """The "host:port" of every replica behind a gRPC target string (as target_string makes
    them): the list of an ``ipv4:``/``ipv6:`` target, the resolved addresses of ``dns:///h:p``
    or of a plain ``h:p``. None for targets this cannot enumerate (``unix:``, ``xds:``, ...)."""
    for scheme in _LITERAL_SCHEMES:
        if target.startswith(scheme):
            rest = target[len(scheme):]
            rest = rest[2:] if rest.startswith("//") else rest
            addresses = [a for a in rest.split(",") if a]
            return addresses or None
    if target.startswith("dns:"):
        rest = target[len("dns:"):]
        if rest.startswith("//"):  # dns://[authority]/host:port: the DNS server is ignored here
            rest = rest[2:].partition("/")[2]
        return _resolve(rest)
    if "://" in target or target.split(":", 1)[0] in ("unix", "unix-abstract", "vsock", "xds"):
        return None
    return _resolve(target)


def host_of(target: str) -> Optional[str]:
    """The host name a TLS certificate is checked against (the target's, not a resolved IP)."""
    rest = target
    if rest.startswith("dns:"):
        rest = rest[len("dns:"):]
        if rest.startswith("//"):
            rest = rest[2:].partition("/")[2]
    parts = _split_host_port(rest)
    return parts[0] if parts else None
