"""The ``rmp-pin`` command line.

The entry point (:mod:`validation.cli.main`), shared options and one module per command.
"""
