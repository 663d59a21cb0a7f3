"""Protocols: Skinner boxes, stimuli, contingencies and staged training, read from YAML files.

The rooms, in the order a file passes through them:

- ``textfile``: reading the file (a regular file, at most 5 MiB of UTF-8);
- ``yaml_loader``: the YAML 1.2 core-schema loader and its limits (``MAX_NODES``, ``MAX_DEPTH``);
- ``yaml_document``: the located document (``loc`` -> node -> line:column), ``parse_yaml``, duplicate keys;
- ``yaml_syntax``, ``look_alike_spaces``: YAML syntax errors in words; look-alikes of a space, named;
- ``scalar_positions``: positions inside scalar values (a fault inside an expression);
- ``validation_problems``, ``allowed_keys``: pydantic errors as located problems; the keys a model allows;
- ``model``, ``schema``: the protocol's pydantic models and their JSON Schema;
- ``overrides``: ``--set key=value``, parsed, applied, and named in the problems it causes;
- ``check`` (the entry point), ``check_names``, ``check_scope``, ``check_phase_graph``, ``finding``: the
  checker, by what each check reasons about;
- ``load``: the three passes (YAML, schema, checker), ``parse_protocol`` and ``load_protocol``.
"""

from skinnerlab.protocol.check import Finding, check_protocol
from skinnerlab.protocol.load import LoadedProtocol, load_protocol, parse_protocol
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
    "parse_protocol",
    "protocol_schema",
    "protocol_schema_text",
]
