"""The ``pcspark`` command line. One module per concept registers its commands on ``main``."""

from __future__ import annotations

import sys

import click

from ..errors import PcsparkError


class _Group(click.Group):
    """Turns every pcspark error into one line on stderr and a non-zero exit."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except (PcsparkError, ValueError, TypeError, OSError) as exc:
            click.echo(f"pcspark: error: {exc}", err=True)
            sys.exit(2)


@click.group(cls=_Group)
@click.version_option(package_name="pcspark")
def main():
    """pcspark: electric sparking between pantograph and catenary."""


from . import spark as _spark  # noqa: E402,F401  (registers its commands)
from . import grid as _grid  # noqa: E402,F401  (registers its commands)
from . import dynamics as _dynamics  # noqa: E402,F401  (registers its commands)
from . import study as _study  # noqa: E402,F401  (registers its commands)
from . import sensitivity as _sensitivity  # noqa: E402,F401  (registers its commands)
from . import linemap as _linemap  # noqa: E402,F401  (registers its commands)

__all__ = ["main"]
