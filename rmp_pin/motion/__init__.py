"""Ship and deck motion.

Ship motion sources (regular waves, records, a sea state) and the deck motion they give
the foot frame.
"""
