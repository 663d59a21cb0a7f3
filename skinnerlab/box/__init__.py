"""The box simulator: executes one protocol's Skinner box step by step, with no I/O."""

from skinnerlab.box.simulator import BoxSimulator, Glimpse

__all__ = ["BoxSimulator", "Glimpse"]
