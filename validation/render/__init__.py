"""Looking at trials.

Meshcat scenes, offline HTML, PNG/MP4 by headless Chromium, and plots.
"""
