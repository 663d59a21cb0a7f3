"""The JSON Schema of protocol files, for editors (yaml-language-server) and other tools.

``schemas/protocol.schema.json`` is this schema, committed so that each protocol's first line,
``# yaml-language-server: $schema=../schemas/protocol.schema.json``, gives completion and checks
in the editor; a test keeps the file in step with the models.
"""

from __future__ import annotations

import json
from typing import Any

from skinnerlab.protocol.model import Protocol

__all__ = ["protocol_schema", "protocol_schema_text"]


def protocol_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a protocol file."""
    schema = Protocol.model_json_schema(mode="validation")
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}


def protocol_schema_text() -> str:
    """The schema as the text of ``schemas/protocol.schema.json``."""
    return json.dumps(protocol_schema(), indent=2, ensure_ascii=False) + "\n"
