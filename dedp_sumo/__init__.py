"""dedp-sumo: optimal traffic control by DEDP + expectation propagation, proven in SUMO."""

__version__ = "0.1.0"
