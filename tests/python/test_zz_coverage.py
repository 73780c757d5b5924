"""Last (pytest runs the files in name order): every C function the
package binds was called by some test of this run (conftest.py counts the
calls). Skipped when only part of the suite was selected."""
import glob
import os

import pytest

from vertex import _ffi

from conftest import CALLS


def test_every_bound_function_was_called(request):
    here = os.path.dirname(os.path.abspath(__file__))
    modules = {os.path.basename(p) for p in glob.glob(os.path.join(here, "test_*.py"))}
    ran = {os.path.basename(str(item.fspath)) for item in request.session.items}
    deselected = request.config.getoption("keyword") or request.config.getoption("markexpr")
    if ran != modules or deselected:
        pytest.skip("only part of the suite ran")
    missing = sorted(n for n in _ffi.PROTOTYPES if CALLS[n] == 0)
    assert not missing, "bound but never called by the tests: %s" % ", ".join(missing)
