"""The ankle/hip strategy recast as a quadratic program.

Hard COP, friction, torque and joint-range limits; OSQP by default.
"""
