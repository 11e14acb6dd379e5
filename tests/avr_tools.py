"""Skip, or fail in CI, the tests that need the AVR toolchain or simavr when they are missing."""

import os
from collections.abc import Sequence

import pytest


def require(missing: Sequence[str], packages: Sequence[str], what: str) -> None:
    """Skip (fail where ``SACNAV_REQUIRE_AVR=1``, as in CI) when any of ``missing`` is."""
    if not missing:
        return
    message = (f"{what} missing ({', '.join(missing)}): `make hardware-tools` installs {' '.join(packages)} "
               f"with apt as root")
    if os.environ.get("SACNAV_REQUIRE_AVR") == "1":
        pytest.fail(message)
    pytest.skip(message)
