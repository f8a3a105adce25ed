"""Test settings shared by tests/: the `slow` marker, which `make test` deselects and `make check` runs."""


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: builds, interrupts and other long tests; run by `make check`, "
                                       "not by `make test`")
