"""Errors that mean "the user's input is wrong": the CLI prints one line and exits with status 2."""


class InputError(Exception):
    """Bad input: an unknown scenario or program, malformed TOML, a value out of range, ..."""
