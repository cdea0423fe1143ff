"""Moving-deck dynamics (thesis §3.3-3.4).

The exact equations of motion, the integrators and the compiled kernel.
"""
