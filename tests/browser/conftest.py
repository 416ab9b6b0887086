"""Headless Chromium (Debian's `chromium` and `chromium-driver`) driven by selenium.

Locally the browser tests skip when no browser is installed; under CI (the `CI`
variable set) a missing browser fails the run, since .ci/run installs it.
"""
from __future__ import annotations

import os
import shutil

import pytest

# without the background-networking flags Chromium makes many refused connections here
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync")



def _unavailable(reason: str):
    if os.environ.get("CI"):
        pytest.fail(f"{reason}; under CI the browser tests must run (.ci/run installs chromium)",
                    pytrace=False)
    pytest.skip(reason)


def _browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        _unavailable("selenium is not installed (pip install -e '.[test]')")
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not binary or not driver:
        _unavailable("chromium and chromedriver are not installed "
                     "(apt-get install chromium chromium-driver)")
    return webdriver, Service, binary, driver


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """open(width, javascript=True) -> a WebDriver; all are quit at the end of the module."""
    webdriver, Service, binary, driver_path = _browser()
    drivers = []

    def open_(width: int, javascript: bool = True):
        opts = webdriver.ChromeOptions()
        opts.binary_location = binary
        for flag in FLAGS:
            opts.add_argument(flag)
        opts.add_argument(f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}")
        opts.add_argument(f"--window-size={width},1000")
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        if not javascript:
            opts.add_experimental_option(
                "prefs", {"profile.managed_default_content_settings.javascript": 2})
        d = webdriver.Chrome(service=Service(driver_path), options=opts)
        drivers.append(d)
        # a headless window is at least 500 px wide: narrower viewports are emulated
        d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                          {"width": width, "height": 1000, "deviceScaleFactor": 1,
                           "mobile": width < 500})
        return d

    yield open_
    for d in drivers:
        d.quit()


@pytest.fixture(scope="module")
def page_url(fresh_report):
    return fresh_report.layout.index_html.as_uri()


@pytest.fixture(scope="module")
def screenshots(tmp_path_factory):
    """Where screenshots go: a temporary folder, never the repository."""
    return tmp_path_factory.mktemp("screenshots")
