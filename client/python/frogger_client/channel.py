"""Channels to one server or to a set of interchangeable replicas.

Every replica computes the same content-addressed model ids, so a client may spread its calls
over all of them: the channel balances calls round-robin over every address the target resolves
to, and gRPC itself retries a call that failed with UNAVAILABLE before the server answered
(a replica going away). Targets:

* ``"127.0.0.1:50051"``: one server;
* ``["127.0.0.1:50051", "127.0.0.1:50052"]``: a static list (becomes ``ipv4:a:p,b:q``);
* ``"dns:///frogger-headless:50051"``: every pod behind a Kubernetes headless Service.
"""

import ipaddress
import json
from typing import Optional, Sequence, Union

import grpc
import grpc.aio  # noqa: F401  (the asyncio API, make_aio_channel)

Target = Union[str, Sequence[str]]

SERVICE_NAME = "frogger.v1.GraspService"


def target_string(target: Target) -> str:
    """The gRPC target for one address or a list of ``host:port`` addresses.

    A list must hold IP literals of one family (gRPC's ``ipv4:``/``ipv6:`` schemes); for host
    names use a resolver target such as ``dns:///name:port``, which yields every address.
    """
    if isinstance(target, str):
        if not target:
            raise ValueError("target: empty address")
        return target
    addresses = list(target)
    if not addresses:
        raise ValueError("target: empty list of addresses")
    if len(addresses) == 1:
        return addresses[0]
    families = set()
    for address in addresses:
        host, separator, port = address.rpartition(":")
        if not separator or not port.isdigit():
            raise ValueError(f"target '{address}': expected HOST:PORT")
        try:
            families.add(ipaddress.ip_address(host.strip("[]")).version)
        except ValueError:
            raise ValueError(
                f"target '{address}': a list of targets needs IP literals; for host names use "
                "a resolver target such as 'dns:///name:port'") from None
    if len(families) != 1:
        raise ValueError("target: a list of targets must not mix IPv4 and IPv6 addresses")
    scheme = "ipv4" if families == {4} else "ipv6"
    return f"{scheme}:{','.join(addresses)}"


def service_config(max_attempts: int = 5) -> str:
    """gRPC service config: round_robin over all resolved addresses, retry on UNAVAILABLE.

    Only UNAVAILABLE is retried by the channel: it is the one code that says the call never ran
    (connection refused or lost). NOT_FOUND and RESOURCE_EXHAUSTED are handled by the client,
    which knows how to re-register a model or wait.
    """
    if not 2 <= max_attempts <= 5:  # gRPC caps retry attempts at 5
        raise ValueError(f"max_attempts {max_attempts}: must be in [2, 5]")
    return json.dumps({
        "loadBalancingConfig": [{"round_robin": {}}],
        "methodConfig": [{
            "name": [{"service": SERVICE_NAME}],
            "retryPolicy": {
                "maxAttempts": max_attempts,
                "initialBackoff": "0.05s",
                "maxBackoff": "1s",
                "backoffMultiplier": 2,
                "retryableStatusCodes": ["UNAVAILABLE"],
            },
        }],
    })


def _open_channel(api, target: Target, root_certificates: Optional[bytes], max_message_mb: int,
                  max_attempts: int):
    """A channel from ``api`` (``grpc`` or ``grpc.aio``, which share the channel constructors)."""
    max_bytes = max_message_mb * 1024 * 1024
    options = [
        ("grpc.service_config", service_config(max_attempts)),
        ("grpc.enable_retries", 1),
        ("grpc.max_send_message_length", max_bytes),
        ("grpc.max_receive_message_length", max_bytes),
    ]
    address = target_string(target)
    if root_certificates is not None:
        credentials = grpc.ssl_channel_credentials(root_certificates=root_certificates)
        return api.secure_channel(address, credentials, options=options)
    return api.insecure_channel(address, options=options)


def replica_channel(api, address: str, root_certificates: Optional[bytes], max_message_mb: int,
                    server_name: Optional[str] = None):
    """A channel to the one replica at ``address`` (pick_first, no retries), from ``api``
    (``grpc`` or ``grpc.aio``): re-registration reaches exactly that replica. With TLS,
    ``server_name`` is the name its certificate is checked against (the target's host)."""
    max_bytes = max_message_mb * 1024 * 1024
    options = [("grpc.max_send_message_length", max_bytes),
               ("grpc.max_receive_message_length", max_bytes),
               ("grpc.enable_retries", 0)]
    if root_certificates is not None:
        if server_name:
            options.append(("grpc.ssl_target_name_override", server_name))
        credentials = grpc.ssl_channel_credentials(root_certificates=root_certificates)
        return api.secure_channel(address, credentials, options=options)
    return api.insecure_channel(address, options=options)


def make_channel(target: Target, *, root_certificates: Optional[bytes] = None,
                 max_message_mb: int = 64, max_attempts: int = 5) -> grpc.Channel:
    """A channel to ``target``: TLS when ``root_certificates`` (PEM bytes) are given."""
    return _open_channel(grpc, target, root_certificates, max_message_mb, max_attempts)


def make_aio_channel(target: Target, *, root_certificates: Optional[bytes] = None,
                     max_message_mb: int = 64, max_attempts: int = 5) -> "grpc.aio.Channel":
    """The asyncio (grpc.aio) twin of make_channel; create it inside a running event loop."""
    return _open_channel(grpc.aio, target, root_certificates, max_message_mb, max_attempts)
