"""The shared layer of the analysis modules: the command line (``cli``: parser, main guard,
``InputError``), the validation tables (``tables``) and the figures (``plotting``)."""

from .cli import InputError, guard, labelled, parser  # noqa: F401
