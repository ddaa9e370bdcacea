"""``python -m geogait``: the command line. :mod:`.common` holds what every subcommand
shares; :mod:`.main` the parser, the gait commands and :func:`~geogait.cli.main.main`;
:mod:`.record`, :mod:`.mobility` and :mod:`.planning` their subcommands."""

from geogait.cli import main  # noqa: F401  (gg.cli.main, whatever was imported before)
