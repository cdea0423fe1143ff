"""The thesis's chapter 5.

Sea-trial data, the 5-s scoring rule, Tables 5.1-5.4, the report and gain tuning.
"""
