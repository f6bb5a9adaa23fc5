"""Replication package of five neuroevolution studies (see README.md)."""

__version__ = "0.1.0"
