"""ctest's entry to the pytest suite: exit 77 (ctest's SKIP_RETURN_CODE) when pytest is missing,
else pytest's own status."""
import sys

try:
    import pytest
except ImportError:
    print("python3-pytest is not installed: the Python module's tests are skipped")
    sys.exit(77)

sys.exit(pytest.main(sys.argv[1:]))
