"""Runs pytest for a ctest of python/CMakeLists.txt; exit 77 (ctest: skipped) when pytest, or a
module named by --needs=MODULE, cannot be imported, with the reason on one line."""
import importlib
import sys


def main():
    args = sys.argv[1:]
    needs = [a.split("=", 1)[1] for a in args if a.startswith("--needs=")]
    args = [a for a in args if not a.startswith("--needs=")]
    for module in ["pytest"] + needs:
        try:
            importlib.import_module(module)
        except ImportError as error:
            package = {"pytest": "python3-pytest",
                       "dask.distributed": "python3-dask and python3-distributed"}.get(module, module)
            print(f"SKIPPED: {module} cannot be imported ({error}); make test installs Debian's "
                  f"{package} where it can")
            sys.exit(77)
    import pytest  # noqa: E402

    sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-rs"] + args))


# Guarded: Dask's worker processes start by importing the main module (multiprocessing spawn).
if __name__ == "__main__":
    main()
