"""The person (thesis ch. 3).

Parameters, the URDF generator, the Pinocchio model and its planar variant.
"""
