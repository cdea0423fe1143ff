"""The thesis's controllers (thesis ch. 4).

Capture point, virtual model control, the ankle and the ankle/hip strategies.
"""
