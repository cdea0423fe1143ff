"""Studies built from trials.

Running set-ups, the demo, sweeps, controller comparison, push recovery, worker pools.
"""
