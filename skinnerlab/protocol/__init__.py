"""Protocols: Skinner boxes, stimuli, contingencies and staged training, read from YAML files."""

from skinnerlab.protocol.check import Finding, check_protocol
from skinnerlab.protocol.load import LoadedProtocol, load_protocol, read_protocol
from skinnerlab.protocol.model import Box, Device, Phase, Protocol, Reinforcer, Stage, Transition, Trial
from skinnerlab.protocol.overrides import Override, parse_override
from skinnerlab.protocol.schema import protocol_schema, protocol_schema_text

__all__ = [
    "Box",
    "Device",
    "Finding",
    "LoadedProtocol",
    "Override",
    "Phase",
    "Protocol",
    "Reinforcer",
    "Stage",
    "Transition",
    "Trial",
    "check_protocol",
    "load_protocol",
    "parse_override",
    "protocol_schema",
    "protocol_schema_text",
    "read_protocol",
]
