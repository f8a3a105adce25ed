"""What the browser tests share: the built site (varp.web.browser.SITE), served locally to one
headless Chromium per test module."""

import pytest

from varp.web.browser import SITE, chromium, serve


@pytest.fixture(scope="module")
def site():
    """(browser context, base URL) of the built site, served locally."""
    if not (SITE / "index.html").is_file():
        pytest.fail(f"{SITE}: no built site; run `make html` (or `make test-html`)")
    with serve(SITE) as base, chromium() as context:
        yield context, base
