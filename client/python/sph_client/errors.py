"""What the client raises: three kinds, as in the C++ client (client/include/sph/client/errors.hpp),
because a caller reacts to each differently."""

from __future__ import annotations

from typing import Any

# The protocol's error codes (protocol/README.md).
PARSE_ERROR = -32700
INVALID_REQUEST = -32600
METHOD_NOT_FOUND = -32601
INVALID_PARAMS = -32602
INTERNAL_ERROR = -32603
UNAUTHORIZED = 1001
JOB_NOT_FOUND = 1002
QUEUE_FULL = 1003
INVALID_CASE = 1004
GONE = 1005
TOO_LARGE = 1006
INVALID_STATE = 1007
BUSY = 1008
UNSUPPORTED_PROTOCOL = 1009


class ClientError(Exception):
    """Anything this client raises."""


class ConnectionLost(ClientError):
    """No connection could be made, it broke, or a reply did not come in time."""


class RemoteError(ClientError):
    """The server answered a request with a JSON-RPC error.

    ``code`` is the JSON-RPC code (1004 for an invalid case, ...), ``message`` the server's
    message ("/dx: must be > 0"), ``data`` its data object ({"path": "/dx"}) or None.
    """

    def __init__(self, method: str, code: int, message: str, data: Any = None) -> None:
        super().__init__(f"{method}: {message} (error {code})")
        self.method = method
        self.code = code
        self.message = message
        self.data = data

    @property
    def path(self) -> str | None:
        """The JSON Pointer the error names (data.path), if any."""
        return self.data.get("path") if isinstance(self.data, dict) else None


class ChecksumError(ClientError):
    """A downloaded file does not match the server's sha256."""
