import pytest


@pytest.fixture
def deg():
    import math

    return math.pi / 180.0
