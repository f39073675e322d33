"""The `tloss` command line (placeholder until the run interface lands)."""
import sys
from importlib.metadata import version


def main(argv=None):
    print(f"tloss {version('lgc-tloss')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
