"""Entry point of ``python -m geogait`` (see ``geogait.cli.main``)."""

import sys

try:
    from geogait.cli.main import main
except KeyboardInterrupt:  # Ctrl-C while importing: one line, as for any interruption
    sys.stderr.write("geogait: error: interrupted (Ctrl-C); no partial file was left\n")
    sys.exit(130)

if __name__ == "__main__":
    sys.exit(main())
