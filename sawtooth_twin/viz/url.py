# SPDX-License-Identifier: MIT
"""Where a live stream may go: the URL of a rerun viewer or server, checked without loading
rerun (the node checks its ``rerun`` parameter with it before it builds the scene)."""
from __future__ import annotations

from urllib.parse import urlsplit

SCHEMES = {"rerun": 443, "rerun+http": 80, "rerun+https": 443}  # -> the port if none is given
DEFAULT_URL = "rerun+http://127.0.0.1:9876/proxy"  # where a spawned viewer listens


def host_port(url: str, *, what: str = "rerun URL") -> tuple[str, int]:
    """(host, port) of a rerun URL ``SCHEME://HOST[:PORT]/proxy``; otherwise ValueError naming
    ``what`` it is, its value and what is allowed."""
    allowed = (f"allowed {' or '.join(s + '://' for s in SCHEMES)}HOST:PORT/proxy, "
               f"e.g. {DEFAULT_URL}")
    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError:   # e.g. a port that is not a number
        raise ValueError(f"{what} {url!r}: {allowed}") from None
    if parts.scheme not in SCHEMES or not parts.hostname or parts.path.rstrip("/") != "/proxy":
        raise ValueError(f"{what} {url!r}: {allowed}")
    return parts.hostname, port or SCHEMES[parts.scheme]


def checked_url(url: str, *, what: str = "rerun URL") -> str:
    """``url`` if rerun can connect to it (see :func:`host_port`)."""
    host_port(url, what=what)
    return url
