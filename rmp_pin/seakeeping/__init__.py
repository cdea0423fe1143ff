"""Seakeeping.

Wave spectra, sea states, hull parameters and the ship's response to waves.
"""
