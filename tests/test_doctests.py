"""The examples in the package docstrings run."""

from __future__ import annotations

import doctest

import hyperarm


def test_package_docstring_examples():
    result = doctest.testmod(hyperarm, verbose=False)
    assert result.attempted >= 4 and result.failed == 0
